# The drag-optimal morphing schedule (docs/schedule.md, README "Morphing that pays"): the
# default aircraft and requirements, objective min_drag, over the default envelope. At low
# speed the span morphing lowers the induced drag (lambda about 0.75 at 40 m/s); from about
# 57 m/s the unmorphed shape has the least drag. `morphfq schedule` on this file exits 0.
name: morphing_min_drag
description: Seed morphing aircraft, least trim drag over the 40-80 m/s, 0-4000 m envelope, category B
expect: level1
expect_min_margin: 0.1   # the floor design.required_margin: min_drag keeps it, no more
aircraft:
  mass_kg: 1247.0
  wing_area_m2: 17.09
  chord_m: 1.74
  span_m: 10.18
  inertia_yy_kg_m2: 4067.5
aerodynamics:
  model: table
  table: data/morphing_aero_table.csv
  table_angle_unit: deg
  fit:
    basis: poly22
    loss: none
  alpha_limit_deg: 12.0
  cl_max: 1.2
derivatives:            # per rad, Nelson's Navion (MODEL.md section 2)
  CLq: 3.8
  CLalpha_dot: 0.0
  Cmq: -9.96
  Cmalpha_dot: -4.36
  CLde: 0.355
  Cmde: -0.923
propulsion:
  model: fixed_thrust   # the seed's assumption: thrust independent of speed
  max_thrust_N: 2500.0
flight_condition:
  speed_m_s: 60.0
  altitude_m: 2000.0
  flight_path_deg: 0.0
  lambda: 0.0
  rho: 0.0
elevator:
  limit_deg: 25.0
  rate_limit_deg_s: 60.0
requirements:
  category: B
  class: I
  # As problems/morphing_navion.yaml: the 50 Hz sampled loop keeps the short period's and the
  # phugoid's zeta and wn within 5 % of the continuous design's (problems/README.md). The
  # schedule verifies through its repair (docs/schedule.md "The verification repair").
  sampled_loop_tolerance: 0.05
  command_response:       # theta to a theta_ref step (problems/README.md)
    settling_time_s: 10.0 # 2 % band
    overshoot_pct: 20.0
controller:
  structure: pitch_attitude_pid
  auto_throttle: false
  actuator_time_constant_s: 0.05
  bounds:                 # two-degree-of-freedom law: setpoint weight b, prefilter Tf_s
    Kp: [0.0, 5.0]
    Ki: [0.0, 21.0]       # the box of morphing_navion.yaml (problems/README.md: the Ki box)
    # Kd: the default box [0, 2] (problems/README.md "The Kd box")
    b: [0.0, 1.0]
    Tf_s: [0.0, 2.0]
design:
  objective: min_drag    # least trim drag with design margin >= required_margin
  required_margin: 0.1
  algorithm: GN_DIRECT_L
  local: LN_COBYLA
  max_evaluations: 4000
  seed: 1
envelope:
  speed_range_m_s: [40.0, 80.0]
  altitude_range_m: [0.0, 4000.0]
  grid: [9, 5]
  smoothness_weight: 0.5
  morphing_rate_limit_1_s: 0.2
  # The least-drag shape jumps between grid points where the elevator trim limit bounds the
  # span morphing (40-45 m/s): no global polynomial follows it (degrees 2-6 leave 12-16 of the
  # 153 verification points below the required margin or untrimmable), the bilinear
  # interpolation of the grid designs does (README "Morphing that pays").
  schedule: bilinear
  margin_reserve: 0.03
