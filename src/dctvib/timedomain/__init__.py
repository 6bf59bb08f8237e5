"""The time domain: transient simulation, synchronizer engagement, gear rattle and the compiled
kernels they share."""
