"""Analyses on a model: dynamic simulation (steady state and linearisation to follow)."""
