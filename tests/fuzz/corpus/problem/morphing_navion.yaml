# The embedded default problem: the seed course paper's morphing aircraft (Navion mass and
# geometry, nine-state morphing table) with Navion rate and control derivatives, cruising
# level at 60 m/s and 2000 m (category B, class I). Format: docs/problem-format.md.
name: morphing_navion
description: Seed morphing aircraft, cruise at 60 m/s, 2000 m, category B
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
  category: B
  class: I
  # The loop flown is sampled at simulation.sample_time_s (0.02 s by default): its short period
  # and phugoid must keep zeta and wn within 5 % of the continuous design's (the validation's
  # sampled-loop tolerance, now a design requirement; problems/README.md).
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
    Ki: [0.0, 21.0]       # the design ends at Ki 11.8, where cap, phase margin and sampled loop meet
    Kd: [0.0, 2.0]
    b: [0.0, 1.0]
    Tf_s: [0.0, 2.0]
design:
  objective: max_margin
  algorithm: GN_DIRECT_L
  local: LN_COBYLA
  max_evaluations: 4000
  seed: 1
envelope:               # morphfq schedule (docs/schedule.md); the other keys keep their defaults
  # The grid designs' tie-break (docs/schedule.md "The gains stage") judges the bilinear
  # interpolation of the grid designs half a cell away; a global quadratic through the same
  # designs leaves 8 of 153 verification points below Level 1.
  schedule: bilinear
uncertainty:            # morphfq robust (docs/robust.md)
  fit_scale: 1.0        # the fitted surfaces' covariance, on: the table has 3 degrees of freedom
  samples: 1000
  seed: 1
  parameters:           # relative bounds of the textbook and mass data
    CLq: {bound: 0.3, distribution: uniform}
    Cmq: {bound: 0.3, distribution: uniform}
    Cmalpha_dot: {bound: 0.3, distribution: uniform}
    CLde: {bound: 0.15, distribution: uniform}
    Cmde: {bound: 0.15, distribution: uniform}
    mass: {bound: 0.1, distribution: normal}
    inertia_yy: {bound: 0.15, distribution: normal}
    thrust: {bound: 0.1, distribution: uniform}
