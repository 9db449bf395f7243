"""python -m cfdemrun.cli: the command line."""
from cfdemrun.cli import main

main()
