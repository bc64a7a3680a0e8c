# Bad problem: an elevator reserve outside (0, 60) deg (the travel the trim must leave)
aircraft:
  mass_kg: 1247.0
  wing_area_m2: 17.09
  chord_m: 1.74
  span_m: 10.18
  inertia_yy_kg_m2: 4067.5
aerodynamics:
  model: table
  table: data/morphing_aero_table.csv
flight_condition:
  speed_m_s: 60.0
  altitude_m: 2000.0
requirements:
  elevator_reserve_deg: 0
