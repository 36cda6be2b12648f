"""What every tribosim node package shares, and nothing else.

Physics (pure Python/numba, no ROS import):

- :mod:`.units` -- the one non-SI unit (rpm);
- :mod:`.validation` -- field-naming errors and the pydantic error formatter;
- :mod:`.bearing_exchange` -- the plain-Python bearing exchange (kinematics out, forces
  back) that the shaft side and the bearing side both speak: the data contract of a step;
- :mod:`.excitation` -- the excitation model (motor torque and ripple, gear mesh forces,
  tabulated input) that the excitation node publishes, the shaft master evaluates between
  exchanges and tribosim runs in process;
- :mod:`.numba_cache` -- the numba on-disk cache policy of every kernel.

ROS adapters (:mod:`.ros`): time stamps, spinning a node with failure reporting,
``ros__parameters`` files, the latched status topic of a node.

The node packages (``tribo_bearing_node``, ``shaft_dynamics_node``, ``excitation_node``)
depend on this package and never on each other's private modules; ``tribosim`` composes
them (docs/architecture.md).
"""
