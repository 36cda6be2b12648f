"""The excitation model at the pinion node (ROS-free; docs/design/excitation.md).

Shared by the excitation node (which publishes it), the ROS shaft master (which
evaluates it on the steps between two exchanges, K > 1) and tribosim (in process):

- :mod:`.excitation_model` -- :class:`~.excitation_model.Excitation`, the excitation
  ``sample(step, t)`` / ``evaluate(t)`` of either source;
- :mod:`.motor` -- the PMSM torque-speed curve and torque ripple;
- :mod:`.gear` -- spur-gear geometry, mesh frequency and mesh forces;
- :mod:`.mesh_stiffness` -- the time-varying mesh stiffness (rectangular wave);
- :mod:`.tabulated` -- forces and torque read from a CSV table;
- :mod:`.series` -- the excitation over many steps (arrays, CSV, spectrum);
- :mod:`.parameters` -- the validated ``motor`` and ``gear`` sections.

The package imports none of its modules, so importing one costs only that module.
"""
