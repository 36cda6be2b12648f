"""Orchestration of the tribodynamic co-simulation.

Configuration, in-process co-simulation, sweeps, the MCAP recorder and bag tools, and
the ``tribosim`` command.
"""
