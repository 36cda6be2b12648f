# Preset "paper": the system of the 2023 study (DESIGN.md section 1).
# SI units throughout: m, s, N, Pa, rad, kg. Speeds are rad/s (rpm in the comments).
# Every section is validated on load; an error names the field, the value and
# what was expected.

bearing:
  pitch_diameter: 0.060          # d_m, m
  roller_diameter: 0.0088        # D, m
  roller_length: 0.015           # total roller length, m
  roller_count: 17               # Z
  bore_diameter: 0.025           # inner-race bore, m
  # Radial clearance C (> 0) or minus the preload interference (< 0), m (DESIGN.md 2.3).
  # The study lists a 2 um radial interference (C = -2.0e-6); its own dry figures
  # (about 0.9 um deformation at about 1.5 kN race force, dry rollers separating
  # under load) are only consistent with near-zero effective preload, so the preset
  # uses C = 0. Set -2.0e-6 for the interference reading.
  radial_clearance: 0.0
  composite_roughness: 91.3e-9   # roller + inner race, m
  cage_angle_offset: 0.0         # theta_0, angle of roller 0 at t = 0, rad
  damping_factor: 1.0e-5         # f_damp (Kramer 0.25e-5 .. 2.5e-5), s
  contact:
    slices: 20                   # number of slices over the active length
    active_length: 0.0138        # l_a: roller length less the end chamfers, m
    crown: flat                  # flat | circular | logarithmic
    crown_drop: 0.0              # crown drop at the roller ends, m (circular/logarithmic)
    load_deflection: power_fit   # power_fit (source eq. 16) | lundberg (exact, eq. 15)

solids:
  elastic_modulus: 210.0e9       # E of roller and race, Pa
  poisson_ratio: 0.3

lubricant:
  dynamic_viscosity: 0.08        # eta_0 at inlet, Pa s
  pressure_viscosity: 2.1e-8     # alpha, 1/Pa
  density: 833.8                 # inlet density, kg/m3

film_solver:
  tolerance: 1.0e-8              # relative change of h_c between iterations (source: 1e-3)
  max_iterations: 50
  # Rule for rollers outside the load zone (DESIGN.md 2.5):
  #   maintain_contact: the study's behaviour, the film is carried by every roller
  #   separate: a roller whose dry approach is below -film_cutoff carries no film
  unloaded_rule: maintain_contact

shaft:
  bearing_span: 0.4725           # distance between the bearing centres, m
  main_diameter: 0.050           # m
  seat_diameter: 0.025           # bearing seats, m
  seat_length: 0.017             # bearing width taken as seat length, m
  elastic_modulus: 210.0e9       # Pa
  poisson_ratio: 0.3
  density: 7850.0                # kg/m3
  elements_per_half_span: 8      # mesh density between a bearing seat and the pinion
  gyroscopic: false
  rayleigh_damping:              # modal damping ratios at two frequencies
    ratios: [0.01, 0.01]         # 1
    frequencies: [500.0, 6000.0] # Hz

gear:
  pinion:
    teeth: 17
    module: 0.004                # normal module, m
    pressure_angle: 0.3490658503988659   # 20 deg, rad
    helix_angle: 0.0             # rad
    tip_diameter: 0.076          # active tip diameter, m
    root_diameter: 0.065         # active root diameter, m
    width: 0.035                 # m
  wheel:
    teeth: 51
    module: 0.004
    pressure_angle: 0.3490658503988659
    helix_angle: 0.0
    tip_diameter: 0.212
    root_diameter: 0.202
    width: 0.030
  # Fluctuation of both mesh-force components at the mesh frequency z_pinion * speed / (2 pi)
  # (the study replaced its transmission model's forces by sinusoids of the same magnitude
  # and frequency): amplitude as a fraction of the mean force, 0 <= b < 1; or
  # "contact_ratio" to derive it from the transverse contact ratio with a rectangular-wave
  # mesh stiffness (0.354 for this pair, an upper estimate; excitation_node.mesh_stiffness).
  mesh_fluctuation: 0.10         # fraction of the mean force (dimensionless)
  mesh_phase: 0.0                # phase of the mesh fluctuation at shaft angle 0, rad
  # Optional tabulated excitation from an external transmission model, replacing the
  # analytic motor torque and mesh forces: a CSV file with columns "time [s], force_y [N],
  # force_z [N], torque_x [N m]" (excitation_node.tabulated; a relative path is resolved
  # against the base_dir given to Excitation.from_config, default the working directory).
  # Absent: analytic excitation. Example (period, s, optional: default the table's span):
  # table:
  #   file: tests/unit/excitation/data/mesh_cycle_12500rpm.csv
  #   periodic: true

motor:
  peak_torque: 68.0              # N m
  rated_power: 54000.0           # W
  max_speed: 2199.114857512855   # 21,000 rpm, rad/s
  # Torque ripple T_mean (1 + amplitude sin(harmonic_order pole_pairs theta + phase)), at
  # harmonic_order * pole_pairs * speed / (2 pi) Hz (5 kHz at 12,500 rpm). Not given by the
  # study; defaults (excitation_node.motor): 6th electrical harmonic, the classic PMSM ripple
  # order from the 5th and 7th space harmonics; an 8-pole rotor; a few per cent amplitude.
  ripple:
    pole_pairs: 4
    harmonic_order: 6            # per electrical revolution
    amplitude: 0.05              # fraction of the mean torque
    phase: 0.0                   # rad

simulation:
  speed: 1308.996938995747       # 12,500 rpm, rad/s
  model: lubricated              # dry | lubricated
  time_step: 5.0e-6              # s
  duration: 0.2                  # s
  roller_decimation: 10          # publish per-roller states every N steps
