"""`python -m tocabs ...` runs the command line."""

from tocabs.cli.entry import run

run()
