# Kinematics of the inner races at the bearing seats for one co-simulation step.
# Arrays are indexed by bearing (0 = input/motor side, 1 = opposite side) and all
# have the same length. Frame: y horizontal, z vertical; the outer races are fixed.

std_msgs/Header header          # stamp = simulation time of this step
uint64 step                     # step index, 0-based
float64 time                    # simulation time of the step, s

float64[] y                     # inner-race centre displacement along y, m
float64[] z                     # inner-race centre displacement along z, m
float64[] ydot                  # inner-race centre velocity along y, m/s
float64[] zdot                  # inner-race centre velocity along z, m/s
float64[] shaft_speed           # shaft (inner race) speed, rad/s (>= 0)
float64[] shaft_angle           # shaft (inner race) rotation angle, rad
