# The morphing aircraft on approach: 40 m/s at 500 m on a -3 deg glide path, judged for
# MIL-F-8785C category C (terminal flight phases). The trim at this speed needs
# CL ~ 0.76 (alpha ~ 7 deg), inside the 12 deg validity limit. On a -3 deg path the aircraft
# glides near idle (L/D ~ 16-19): the throttle reserve below makes the design morph for drag.
# Format: docs/problem-format.md; purpose: problems/README.md.
name: morphing_approach_c
description: Seed morphing aircraft on approach, 40 m/s, 500 m, -3 deg, category C
expect: level1
expect_min_margin: 0.2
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
  speed_m_s: 40.0
  altitude_m: 500.0
  flight_path_deg: -3.0
  lambda: 0.0
  rho: 0.0
elevator:
  limit_deg: 25.0
  rate_limit_deg_s: 60.0
requirements:
  category: C
  class: I
  # As problems/morphing_navion.yaml: the 50 Hz sampled loop keeps the short period's and the
  # phugoid's zeta and wn within 5 % of the continuous design's (problems/README.md).
  sampled_loop_tolerance: 0.05
  command_response:       # theta to a theta_ref step (problems/README.md)
    settling_time_s: 10.0 # 2 % band
    overshoot_pct: 20.0
  # The trim throttle keeps 5 % of its range (125 N of the 2500 N) free on each side, so that
  # the auto-throttle can take thrust off: unmorphed, this approach trims at throttle 0.045 and
  # from 45 m/s up near idle; the design adds drag by morphing instead (problems/README.md
  # "The throttle reserve on approach"). The value is the designer's: no standard gives one.
  throttle_reserve: 0.05
  # And the trim elevator leaves 7 deg of the 25 deg travel: the validation's 5 deg attitude
  # step takes about 1.4 deg of elevator per degree. Without it a search that morphs for drag
  # can trim at -23 deg, and the step then rides the stop for a minute.
  elevator_reserve_deg: 7.0
controller:
  structure: pitch_attitude_pid
  # The speed loop on the throttle: at fixed thrust near idle (throttle 0.05) a 5 deg
  # attitude step on the glide path bleeds the speed from 40 to 26 m/s, alpha passes the 12 deg
  # validity limit and the elevator ends on its 25 deg stop, so theta never holds the command
  # (problems/README.md "Approach and category A").
  auto_throttle: true
  actuator_time_constant_s: 0.05
  # The speed-loop gains are given, not searched: no requirement judges the speed response and
  # the model has no engine lag, so the design margin does not place them (problems/README.md).
  # Kp_V 0.2: a 1 m/s error takes 20 % of the 2500 N, a speed loop of time constant
  # m / (T_max Kp_V) = 2.5 s; Ki_V 0.008: integral time Kp_V / Ki_V = 25 s.
  gains:
    Kp_V: 0.2
    Ki_V: 0.008
  bounds:                 # two-degree-of-freedom law: setpoint weight b, prefilter Tf_s
    Kp: [0.0, 5.0]
    Ki: [0.0, 30.0]       # the schedule's grid reaches Ki 23.6 (box 21 held it at 21); the design ends at Ki 12.7
    Kd: [0.0, 2.0]
    b: [0.0, 1.0]
    Tf_s: [0.0, 2.0]
    Kp_V: [0.2, 0.2]      # fixed (above)
    Ki_V: [0.008, 0.008]
design:
  objective: max_margin
  algorithm: GN_DIRECT_L
  local: LN_COBYLA
  max_evaluations: 4000
  seed: 1
envelope:               # morphfq schedule: approach speeds, 1.3 Vs (40.6 m/s at sea level) to 50 m/s
  speed_range_m_s: [40.0, 50.0]
  altitude_range_m: [0.0, 2000.0]
  schedule: bilinear    # the reserve's kink (no morphing below ~40 m/s) defeats a quadratic fit
