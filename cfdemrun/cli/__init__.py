"""Command line: a thin layer over the families' stages and the studies. Exit codes: 0 ok, 2 bad input
(a run directory held by another run included), 3 solver failure (a full disk included), 130
interrupted (Ctrl-C), 143 stopped by SIGTERM (129 SIGHUP)."""
from .common import main
from . import results, scenes, studies  # their commands register on main

__all__ = ["main", "results", "scenes", "studies"]
