"""Orchestration of the tribodynamic co-simulation: configuration, in-process co-simulation, sweeps, MCAP recorder and bag tools, the tribosim command."""
