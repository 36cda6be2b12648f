# Per-roller states of every bearing at one co-simulation step (published by the
# shaft node at a configurable decimation of the steps).

std_msgs/Header header          # stamp = simulation time of the step
uint64 step                     # step index, 0-based
RollerStates[] bearings         # one entry per bearing, in bearing order
