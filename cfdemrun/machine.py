"""What this machine has, for the preflight's "does it fit" checks: memory and cores."""
from __future__ import annotations

import os


def memory_mb() -> float:
    """Physical memory [MB] (of the node a run starts on)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") / 1e6
    except (ValueError, OSError, AttributeError):
        return 8e3  # a conservative laptop where the OS does not say


def cores() -> int:
    return os.cpu_count() or 1
