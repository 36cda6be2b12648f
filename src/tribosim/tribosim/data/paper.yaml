# Preset "paper": the system of the 2023 study (docs/design/system.md 1.4).
# SI units throughout: m, s, N, Pa, rad, kg. Speeds are rad/s (rpm in the comments).
# Every section is validated on load; an error names the field, the value and
# what was expected.

bearing:
  pitch_diameter: 0.060          # d_m, m
  roller_diameter: 0.0088        # D, m
  roller_length: 0.015           # total roller length, m
  roller_count: 17               # Z
  bore_diameter: 0.025           # inner-race bore, m
  # Radial clearance C (> 0) or minus the preload interference (< 0), m (docs/design/contact.md 4.1-4.2).
  # CALIBRATED, not a datum: the study lists a 2 um radial interference (C = -2.0e-6,
  # still runnable); -0.494e-6 is the effective interference (fit relief, ring compliance)
  # that fits the study's three dry-vs-lubricated ratios at 21,000 rpm together
  # (contact stiffness, contact force, bearing stiffness; `tribosim calibrate` on
  # config/targets_questa2023.yaml, docs/design/calibration.md 17.4). Everything else
  # stays predicted (film, lambda, separation, forces and deformations at resonance).
  radial_clearance: -0.494e-6
  composite_roughness: 91.3e-9   # roller + inner race, m
  cage_angle_offset: 0.0         # theta_0, angle of roller 0 at t = 0, rad
  damping_factor: 1.0e-5         # f_damp (Kramer 0.25e-5 .. 2.5e-5), s
  contact:
    slices: 20                   # number of slices over the active length
    active_length: 0.0138        # l_a: roller length less the end chamfers, m
    crown: flat                  # flat | circular | logarithmic
    crown_drop: 0.0              # crown drop at the ends of the active length, m (circular/logarithmic)
    crown_design_load: 1000.0    # design load Q_d of the logarithmic profile, N
    load_deflection: power_fit   # power_fit (source eq. 16) | lundberg (exact, eq. 15)
  # Fatigue life rating (docs/design/rating_life.md). The study gives no load ratings and
  # its bearing is no catalogue size: both are ISO's values for the geometry above.
  life:
    # C_r, N: ISO 281:2007 (radial roller bearings) for D_we = 8.8 mm, d_m = 60 mm, Z = 17,
    # L_we = l_a = 13.8 mm, b_m = 1.1, f_c(0.1467) = 88.0 (rating_life.dynamic_load_rating);
    # the static rating of the validity bound is C_0 = 77,514 N (ISO 76, validity.py)
    dynamic_load_rating: 64537.0
    fatigue_load_limit: 9453.0   # C_u = C_0 / 8.2, N (ISO 281:2007 Annex B, d_m <= 100 mm)
    contamination_factor: 0.5    # e_C (ISO 281:2007 Table 13: normal cleanliness, 0.6-0.5)
    reliability: 90.0            # %, a_1 = 1 (ISO 281:2007 Table 12)

solids:
  elastic_modulus: 210.0e+9       # E of roller and race, Pa
  poisson_ratio: 0.3

lubricant:
  dynamic_viscosity: 0.08        # eta_0 at inlet, Pa s
  pressure_viscosity: 2.1e-8     # alpha, 1/Pa
  density: 833.8                 # inlet density, kg/m3 (the study's); nu = eta_0/rho = 95.9 mm2/s for kappa of ISO 281
  # Film corrections (docs/design/film_corrections.md). The study is isothermal
  # and fully flooded, so these defaults reproduce it; the thermal properties below are
  # NOT the study's (it gives none): assumed values typical of a mineral oil of this
  # viscosity class near its operating temperature, used only when a correction is on.
  thermal: isothermal            # isothermal | murch_wilson | gupta (inlet shear heating)
  temperature_viscosity: 0.03    # beta = -(1/eta) d eta/dT, 1/K (assumed)
  thermal_conductivity: 0.13     # k_f, W/(m K) (assumed)
  starvation: flooded            # flooded | chevalier (inlet oil layer model)
  inlet_oil_layer: 1.0e-6        # h_oil, inlet oil layer on both surfaces, m (starved only)
  starvation_exponent: 2.0       # gamma of Chevalier et al.'s law, 1 (assumed; reported 3 circular .. 15 wide contacts, docs/design/film_corrections.md 18.2)

film_solver:
  tolerance: 1.0e-8              # relative change of h_c (and delta) between iterations, 1 (source: 1e-3)
  max_iterations: 50             # cap of the (Newton) film-load iterations per roller
  # Rule for rollers outside the load zone (docs/design/film_load.md 5.4):
  #   maintain_contact: the study's behaviour; the Dowson-Toyoda film is used at every
  #     load, so every roller keeps a (possibly tiny) load and none separates
  #   separate: below film_cutoff_load the film is held at h_c(film_cutoff_load) instead
  #     of growing without bound as Q -> 0; a roller whose dry approach a/2 - C is below
  #     -h_c(film_cutoff_load) separates (zero force and stiffness, continuous)
  unloaded_rule: maintain_contact
  film_cutoff_load: 1.0          # Q_cut of the separate rule, N

shaft:
  # Stepped steel shaft (docs/design/system.md 1.4, beam_element.md 8.3): seats of seat_length centred on the bearing
  # centres, the main body between them, the pinion (its section and disk) at mid-span. The shaft
  # runs from x = 0 (motor end, bearing 0) to x = bearing_span + seat_length.
  bearing_span: 0.4725           # distance between the bearing centres, m
  main_diameter: 0.050           # m
  seat_diameter: 0.025           # bearing seats, m
  seat_length: 0.017             # bearing width taken as seat length, m
  elastic_modulus: 210.0e+9       # Pa
  poisson_ratio: 0.3             # 1 (also sets the shear coefficient 6(1+nu)/(7+6nu))
  density: 7850.0                # kg/m3
  # Mesh: Timoshenko elements between a seat and the pinion, and between a seat end and
  # the bearing centre. The default (8, 1; 104 DOFs) keeps every mode below 7.5 kHz within
  # 0.8 % of a converged mesh (the 17x mesh order reaches 6 kHz at 21,000 rpm).
  elements_per_half_span: 8
  elements_per_half_seat: 1
  gyroscopic: false              # gyroscopic matrices of the shaft and the pinion
  gravity: 9.81                  # m/s2 along -z (z vertical); 0 drops the weight (75 N)
  # Outer diameter of the annulus (inner diameter = main_diameter, or the pinion section's;
  # width = pinion width) that stands for the pinion's mass and inertia: pitch | root | tip
  pinion_mass_diameter: pitch
  # Shaft section over the pinion face width, m (docs/design/beam_element.md 8.4): the
  # pinion is cut on the shaft (a separate gear would have a 4 mm rim under its 58 mm
  # root on this 50 mm shaft), so the pinion body stiffens the shaft there. null: no
  # section (the pinion as mass only).
  # CALIBRATED, not a datum: against the study's two resonance speeds (12,250 rpm dry,
  # 12,500 rpm lubricated; config/targets_questa2023.yaml, docs/design/calibration.md
  # 17.4). The fit runs to the upper end of the physical range, the pitch diameter
  # (the whole pinion body as a solid pitch cylinder, the body whose mass the model
  # uses; the involute section's bending equivalent is 67.8 mm): dry 12,239 rpm,
  # lubricated 12,282 rpm (1.7 % low). Everything else stays predicted.
  pinion_section_diameter: 0.068
  rayleigh_damping:              # C = a M + b K from modal damping ratios at two frequencies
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
  # mesh stiffness (0.354 for this pair, an upper estimate; tribo_common.excitation.mesh_stiffness).
  mesh_fluctuation: 0.10         # fraction of the mean force (dimensionless)
  mesh_phase: 0.0                # phase of the mesh fluctuation at shaft angle 0, rad
  # Optional tabulated excitation from an external transmission model, replacing the
  # analytic motor torque and mesh forces: a CSV file with columns "time [s], force_y [N],
  # force_z [N], torque_x [N m]" (tribo_common.excitation.tabulated; a relative path is resolved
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
  # study; defaults (tribo_common.excitation.motor): 6th electrical harmonic, the classic PMSM ripple
  # order from the 5th and 7th space harmonics; an 8-pole rotor; a few per cent amplitude.
  ripple:
    pole_pairs: 4
    harmonic_order: 6            # per electrical revolution
    amplitude: 0.05              # fraction of the mean torque
    phase: 0.0                   # rad

simulation:
  speed: 1308.996938995747       # 12,500 rpm, rad/s
  model: lubricated              # dry | lubricated
  time_step: 5.0e-6              # s (envelope within 1.5 % of the converged one at 12,500 rpm, 1.7 % above the lubricated 17x crossing)
  duration: 0.2                  # s
  roller_decimation: 10          # per-roller states every N steps
  # Communication step K: exchange with the bearing every K structural steps, the
  # bearing's tangent model F0 - K0 dq - C0 dqdot + G0 dangle in between (1 = lockstep).
  # auto: the K of the model and the exchange delay from benchmarks/bench_exchange_accuracy.py,
  # the largest K keeping every envelope within 1 % of the lockstep at 1,000 rpm, the
  # lubricated resonance and 21,000 rpm: lubricated 10 at d = 0 (0.17 %), 5 at d = 1 or 2;
  # dry 2 at d = 0 or 1 (0.69 %), 1 at d = 2 (tribo_common.simulation.auto_exchange_every).
  exchange_every: auto
  # Exchange delay d (pipelining): apply the answer of the exchange d exchanges earlier,
  # extrapolated, while up to d requests are outstanding (0 = wait for every answer).
  # With exchange_every: auto, the K above follows d.
  exchange_delay: 0

integrator:
  # Generalised-alpha family: newmark (beta, gamma; 1/4, 1/2 = average acceleration, no
  # numerical damping) | hht (hht_alpha in [-1/3, 0]) | generalized_alpha (rho_infinity)
  scheme: newmark
  newmark_beta: 0.25             # 1
  newmark_gamma: 0.5             # 1
  hht_alpha: -0.05               # 1
  rho_infinity: 0.9              # 1, high-frequency spectral radius
  # Bearing coupling: linearly_implicit = one bearing evaluation per step at the Newmark
  # predictor, tangents in the implicit solve (what the ROS transport does); newton =
  # iterate to newton_tolerance (relative force residual, floor 1 N)
  mode: linearly_implicit
  newton_tolerance: 1.0e-10      # 1
  newton_max_iterations: 20      # bearing evaluations per step at most
  initial_state: static          # static (equilibrium under weight + mean excitation) | rest
  output_decimation: 1           # record every N steps
  tracked_bearing: 0             # per-roller history of this bearing ...
  tracked_roller: 0              # ... and roller
  reduction: none                # none | craig_bampton (boundary: seats + pinion)
  interior_modes: 20             # fixed-interface modes kept by craig_bampton
