"""`python -m tocabs ...` runs the command line."""

from tocabs.cli.main import main

main()
