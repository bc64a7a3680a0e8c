# The default morphing aircraft and flight condition (60 m/s, 2000 m, level), judged for
# MIL-F-8785C category A (rapid manoeuvring, precision tracking): the tighter short-period
# damping band [0.35, 1.30] and the CAP and frequency floors of category A.
# Format: docs/problem-format.md; purpose: problems/README.md.
name: morphing_category_a
description: Seed morphing aircraft, 60 m/s, 2000 m, category A
expect: level1
expect_min_margin: 0.15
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
  category: A
  class: I
  # As problems/morphing_navion.yaml: the 50 Hz sampled loop keeps the short period's and the
  # phugoid's zeta and wn within 5 % of the continuous design's (problems/README.md).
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
    Ki: [0.0, 21.0]       # the box of morphing_navion.yaml; the design ends at Ki 12.2
    Kd: [0.0, 2.0]
    b: [0.0, 1.0]
    Tf_s: [0.0, 2.0]
design:
  objective: max_margin
  algorithm: GN_DIRECT_L
  local: LN_COBYLA
  max_evaluations: 4000
  seed: 1
