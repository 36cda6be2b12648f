# Excitation acting on the shaft at one step of the simulation clock.
# Frame: x along the shaft axis, y horizontal (gear tangential direction),
# z vertical (gear radial direction). SI units throughout.

std_msgs/Header header          # stamp = simulation time of this step; frame_id = "shaft"
uint64 step                     # step index, 0-based; time = step * time_step
float64 time                    # simulation time of the step, s (exact copy of the stamp)

float64 shaft_speed             # imposed shaft speed, rad/s
float64 shaft_angle             # shaft rotation angle, rad

float64 motor_torque_mean       # mean motor torque from the torque-speed curve, N m
float64 motor_torque            # instantaneous motor torque including ripple, N m

float64 mesh_force_tangential   # gear mesh force, tangential component (along y), N
float64 mesh_force_radial       # gear mesh force, radial component (along z), N

float64 force_y                 # force applied at the pinion node along y, N
float64 force_z                 # force applied at the pinion node along z, N
float64 torque_x                # torque applied at the pinion node about x, N m
