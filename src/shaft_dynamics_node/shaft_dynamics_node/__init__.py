"""Flexible Timoshenko finite-element shaft, modal analysis and implicit integrator; the co-simulation master node."""
