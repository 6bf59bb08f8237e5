"""Nonlinear periodic steady state: harmonic balance with continuation and Floquet stability
(:mod:`.harmonic_balance`)."""
