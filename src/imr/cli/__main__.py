"""`python -m imr.cli`: the same as the `imr` command."""

from imr.cli import main

main()
