# Per-roller state of one bearing. Arrays are indexed by roller (length Z).

uint32 bearing_index            # which bearing these rollers belong to
float64[] angle                 # roller azimuth theta_j, from +z towards +y, rad
float64[] contact_force         # roller-inner race contact force Q_j, N
float64[] film_thickness        # central EHL film thickness h_c,j, m (0 in the dry model)
float64[] deformation           # contact deformation delta_j, m (<= 0: separated)
float64[] contact_stiffness     # contact stiffness K_c,j = dQ/d(delta), N/m
float64[] film_stiffness        # EHL film stiffness K_EHL,j = -dQ/dh_c (positive), N/m
float64[] lambda_ratio          # film parameter h_c,j / composite roughness, 1
