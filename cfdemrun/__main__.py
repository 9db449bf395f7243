"""python -m cfdemrun: the command line, by the interpreter's own path (what batch jobs call)."""
from cfdemrun.cli import main

main(prog_name="cfdemrun")
