# morphing_constant_power.yaml (the realistic constant-power propeller, 153 kW, eta 0.8, and the
# one-degree-of-freedom pitch-attitude PID with the default bounds) scheduled for the least
# power required P = D V / eta over the default envelope (README "Morphing that pays").
# `morphfq schedule` on this file exits 0. What the margin reserve costs: with this controller
# the largest margin falls as the span grows at 40 m/s (0.130 at lambda 0.56, 0.115 at 0.75),
# so the reserve holds lambda at 0.56 where a design without it morphs to 0.75 (+0.97 % power
# at 40 m/s, 0 m; the single-point check reports it as the reserve cost).
# Format: docs/problem-format.md; purpose: problems/README.md.
name: morphing_constant_power_min_power
description: Seed morphing aircraft, least power required over the 40-80 m/s, 0-4000 m envelope, constant-power propeller, category B
expect: level1
expect_min_margin: 0.1   # the floor design.required_margin: min_power keeps it, no more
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
  model: constant_power
  max_power_W: 153000.0
  efficiency: 0.8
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
controller:
  structure: pitch_attitude_pid
  auto_throttle: false
  actuator_time_constant_s: 0.05
design:
  objective: min_power   # least power required D V / eta with design margin >= required_margin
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
  # As problems/morphing_min_drag.yaml: the bilinear schedule, and grid designs with margin
  # >= 0.13 and trim within 97 % of the elevator travel so that the schedule between them
  # keeps 0.1 (with reserve 0 and 0.01, 3 and 1 of the 153 verification points fall below).
  schedule: bilinear
  margin_reserve: 0.03
