# morphing_constant_power.yaml (the realistic constant-power propeller, 153 kW, eta 0.8) with the
# two-degree-of-freedom pitch-attitude law and the tracking and sampled-loop requirements of the
# default problem, scheduled for the least power required P = D V / eta over the default
# envelope (README "Morphing that pays"). `morphfq schedule` on this file exits 0. The margin
# reserve binds on the elevator travel at 40 m/s, 4000 m (+1.41 % power; the single-point check
# reports it as the reserve cost).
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
  # As problems/morphing_navion.yaml: the 50 Hz sampled loop within 5 % of the continuous
  # design, and the theta step an autopilot user accepts (problems/README.md).
  sampled_loop_tolerance: 0.05
  command_response:       # theta to a theta_ref step
    settling_time_s: 10.0 # 2 % band
    overshoot_pct: 20.0
controller:
  structure: pitch_attitude_pid
  auto_throttle: false
  actuator_time_constant_s: 0.05
  bounds:                 # two-degree-of-freedom law: setpoint weight b, prefilter Tf_s
    Kp: [0.0, 5.0]
    Ki: [0.0, 30.0]       # problems/README.md "The least-power problem"
    # Kd: the default box [0, 2]
    b: [0.0, 2.0]         # b's whole range: with [0, 1] b sits on 1 at 1-4 grid points
    Tf_s: [0.0, 2.0]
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
  # As problems/morphing_min_drag.yaml: the bilinear schedule. Grid designs with margin
  # >= 0.15 so that the schedule between them keeps 0.1: with the sampled-loop requirement
  # reserve 0.03 and 0.04 leave 5 and 2 of the 153 verification points below (problems/README.md).
  schedule: bilinear
  margin_reserve: 0.05
