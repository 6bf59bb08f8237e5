"""Plotting of result objects (matplotlib); never imported by the numerics."""
