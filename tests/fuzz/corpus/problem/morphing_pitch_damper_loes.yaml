# The default cruise point (60 m/s, 2000 m, category B) with a pitch damper, required to be
# Level 1 also by its low-order equivalent system (requirements.equivalent_system): the design
# search fits the LOES of every candidate's q response to the pilot's elevator command
# (warm-started from the previous candidate, docs/equivalent-systems.md). The phugoid of this
# small aircraft (about 0.2 rad/s) lies inside MIL-STD-1797A's 0.1-10 rad/s band, where the
# short-period form cannot follow it, so the fit band is 1-10 rad/s
# (requirements.equivalent_system_band_rad_s). Format: docs/problem-format.md; purpose:
# problems/README.md.
name: morphing_pitch_damper_loes
description: Pitch damper at the default cruise point, Level 1 by the equivalent system too
expect: level1
expect_min_margin: 0.007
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
  equivalent_system: true
  equivalent_system_band_rad_s: [1.0, 10.0]
controller:
  structure: pitch_damper
  auto_throttle: false
  actuator_time_constant_s: 0.05
  bounds:
    Kq: [0.0, 2.0]
design:
  objective: max_margin
  algorithm: GN_DIRECT_L
  local: LN_COBYLA
  max_evaluations: 4000
  seed: 1
envelope:               # morphfq schedule: where a pitch damper can be Level 1 (problems/README.md)
  speed_range_m_s: [60.0, 80.0]   # below 60 m/s no Kq holds the phugoid's damping 0.04
  altitude_range_m: [0.0, 2000.0] # at 60 m/s, 3000 m neither
  schedule: bilinear
