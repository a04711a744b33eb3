"""Compiled numerical core: plain arrays in, plain arrays out; no units, no I/O, no plotting."""
