"""Analyses on a model: dynamic simulation, steady state, linearisation (modes, frequency responses)."""
