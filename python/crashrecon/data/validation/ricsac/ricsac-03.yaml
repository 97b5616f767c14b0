schema: crashrecon-validation-ricsac/1
test: 3
title: 'RICSAC 3: 10 deg front to rear, 1974 Ford Torino / 1974 Ford Pinto (stationary)'
configuration:
  group: front_to_rear_10
  printed: 10 deg front to rear
  source: NEADES2011
  at: Table 5.6
vehicles:
  v1:
    name: 1974 Ford Torino
    model: ricsac-torino-1974
    model_note: 'named: 1974 Ford Torino (DAY2004 Table 3)'
    mass:
      value: 2244.0
      unit: kg
      printed: 2244 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 5413.0
      unit: kg m^2
      printed: 5413 kg m^2
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      note: CRASH3 size-category value (I/m constant per class), not measured
    length:
      value: 5.41
      unit: m
      printed: 541 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      note: CRASH3 size-category default
    width:
      value: 1.96
      unit: m
      printed: 196 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      note: CRASH3 size-category default
    cg_to_front_bumper:
      value: 2.51
      unit: m
      printed: 251 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample) column 'Cg to F'
      note: CRASH3 size-category default
    cg_to_rear_bumper:
      value: 2.9
      unit: m
      printed: 290 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample) column 'Cg to R'
      note: CRASH3 size-category default
    damage:
      face: front
      face_note: vehicle 1's front strikes the rear of the stationary vehicle 2 (NEADES2011 Table 5.6)
      length_L:
        value: 0.76
        unit: m
        printed: 76 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.56
        unit: m
        printed: 56 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.05
        - 0.05
        - 0.04
        - 0.04
        - 0.05
        - 0.06
        unit: m
        printed: 5, 5, 4, 4, 5, 6 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      stiffness_A:
        value: 62400.0
        unit: N/m
        printed: 624 N/cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
      stiffness_B:
        value: 230000.0
        unit: N/m^2
        printed: 23 N/cm^2
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
    name_source:
      source: DAY2004
      at: Table 3; also VC_R3
    delta_v:
      brach_smith_2002:
        value: 4.2
        unit: m/s
        printed: 4.2 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 4.25
        unit: m/s
        printed: 4.25 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 4.15
        unit: m/s
        printed: 4.15 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
      day_2004:
        value: 4.2022
        unit: m/s
        printed: 9.4 mph
        source: DAY2004
        at: 'Table 7 Experiment row (VC-3); source per Day: Brach & Smith 2002'
    impact_speed_sources:
      neades2011_measured:
        value: 9.4
        unit: m/s
        printed: 9.4 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 9.48
        unit: m/s
        printed: 9.48 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      day2004:
        value: 9.4907
        unit: m/s
        printed: 21.23 mph
        source: DAY2004
        at: Table 3 / test description
      bogdanovic_table1:
        value: 9.5
        unit: m/s
        printed: 34.2 km/h
        source: BOGDANOVIC
        at: Table 1 (test collision velocity)
    impact_speed:
      value: 9.48
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources; Day 2004 prints 21.23 mph (9.49 m/s)'
  v2:
    name: 1974 Ford Pinto (stationary)
    model: ricsac-pinto-1974
    model_note: 'named: 1974 Ford Pinto (DAY2004 Table 3)'
    mass:
      value: 1415.0
      unit: kg
      printed: 1415 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 2692.0
      unit: kg m^2
      printed: 2692 kg m^2
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      note: CRASH3 size-category value (I/m constant per class), not measured
    length:
      value: 4.44
      unit: m
      printed: 444 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      note: CRASH3 size-category default
    width:
      value: 1.71
      unit: m
      printed: 171 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      note: CRASH3 size-category default
    cg_to_front_bumper:
      value: 2.12
      unit: m
      printed: 212 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample) column 'Cg to F'
      note: CRASH3 size-category default
    cg_to_rear_bumper:
      value: 2.33
      unit: m
      printed: 233 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample) column 'Cg to R'
      note: CRASH3 size-category default
    damage:
      face: rear
      face_note: vehicle 1's front strikes the rear of the stationary vehicle 2 (NEADES2011 Table 5.6)
      length_L:
        value: 0.76
        unit: m
        printed: 76 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.13
        unit: m
        printed: 13 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.17
        - 0.17
        - 0.15
        - 0.13
        - 0.1
        - 0.08
        unit: m
        printed: 17, 17, 15, 13, 10, 8 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      stiffness_A:
        value: 68400.0
        unit: N/m
        printed: 684 N/cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
      stiffness_B:
        value: 280000.0
        unit: N/m^2
        printed: 28 N/cm^2
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
    name_source:
      source: DAY2004
      at: Table 3; also VC_R3
    delta_v:
      brach_smith_2002:
        value: 6.88
        unit: m/s
        printed: 6.88 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 7.06
        unit: m/s
        printed: 7.06 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 6.83
        unit: m/s
        printed: 6.83 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
      day_2004:
        value: 6.8844
        unit: m/s
        printed: 15.4 mph
        source: DAY2004
        at: 'Table 7 Experiment row (VC-3); source per Day: Brach & Smith 2002'
    impact_speed_sources:
      neades2011_measured:
        value: 0.0
        unit: m/s
        printed: 0.0 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 0.0
        unit: m/s
        printed: 0.0 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      day2004:
        value: 0.0
        unit: m/s
        printed: 0.0 mph
        source: DAY2004
        at: Table 3 / test description
    impact_speed:
      value: 0.0
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources; Day 2004 prints 21.23 mph (9.49 m/s)'
measured_velocities:
  frame: vossou2018
  v1:
    initial:
      value:
      - -9.48
      - 0.0
      - 0.0
      unit: m/s, m/s, rad/s
      printed: -9.48, 0.0 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -5.34
      - -0.32
      - -0.42
      unit: m/s, m/s, rad/s
      printed: -5.34, -0.32 m/s, -0.42 rad/s
      source: VOSSOU2018
      at: Table 1
    axis_angle_theta:
      value: 0.0
      unit: deg
      printed: 0.0 deg
      source: VOSSOU2018
      at: Table 2
      note: angle of the vehicle axis to global x, modulo 180 deg
  v2:
    initial:
      value:
      - 0.0
      - 0.0
      - 0.0
      unit: m/s, m/s, rad/s
      printed: 0.0, 0.0 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -6.73
      - 1.14
      - -0.42
      unit: m/s, m/s, rad/s
      printed: -6.73, 1.14 m/s, -0.42 rad/s
      source: VOSSOU2018
      at: Table 1
    axis_angle_theta:
      value: 170.0
      unit: deg
      printed: 170.0 deg
      source: VOSSOU2018
      at: Table 2
      note: angle of the vehicle axis to global x, modulo 180 deg
  crush_surface_angle_Gamma:
    value: -10.0
    unit: deg
    printed: -10.0 deg
    source: VOSSOU2018
    at: Table 2
    note: crush surface at angle Gamma to the y axis
brach1987:
  restitution_e:
    value: 0.217
    unit: '1'
    printed: '0.217'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '2217' read as .217
  impulse_ratio_mu:
    value: -0.065
    unit: '1'
    printed: '-0.065'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '~ 065' read as -.065 (front-to-rear group has negative mu)
  initial_system_energy:
    value: 100726.427
    unit: J
    printed: 74292 ft-lb
    source: BRACH1987
    at: Table 1
  experimental_energy_loss:
    value: 34548.953
    unit: J
    printed: 25482 ft-lb
    source: BRACH1987
    at: Table 1
vossou2018_pim_errors:
  what: errors (PIM minus measured) of the separation velocities of Vossou & Koulocheris' least-squares PIM reconstruction with the
    initial velocities known (their FC1)
  v1:
    value:
    - 0.08
    - 0.4
    - 0.36
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
  v2:
    value:
    - -0.29
    - 0.0
    - 0.36
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
day2004:
  frame: day2004
  day_id: VC-3
  sim_start_is_impact: true
  note: Acceleration pulses (Fig. 9 bottom) start at t = 0-0.02 s, so the t=0 state is the impact (first-contact) state.
  v1:
    impact:
      x:
        value: 2.5207
        unit: m
        printed: 8.27 ft
        source: DAY2004
        at: Fig. 9 (VC-3 = RICSAC 3), p.12 X panel; vector start point (t=0) of the solid SIMON and EDSMAC4 curves, left axis
        uncertainty: 0.042672
      y:
        value: 2.5268
        unit: m
        printed: 8.29 ft
        source: DAY2004
        at: Fig. 9 (VC-3 = RICSAC 3), p.12 Y panel; vector start point (t=0) of the solid SIMON and EDSMAC4 curves, left axis (EDSMAC4
          8.29, SIMON sprung-mass CG 8.32)
        uncertainty: 0.009144
      heading:
        value: 0.0
        unit: deg
        printed: 0.0 deg
        source: DAY2004
        at: Fig. 9 (VC-3 = RICSAC 3), p.12 heading panel; vector start point (t=0) of the solid SIMON and EDSMAC4 curves, left axis
        uncertainty: 0.05
      speed:
        value: 9.4772
        unit: m/s
        printed: 21.2 mph
        source: DAY2004
        at: 'Fig. 9 (VC-3 = RICSAC 3), p.12 velocity panel t=0 (Day text/Table 3: 21.23 mph)'
        uncertainty: 0.022352
    rest:
      x:
        value: 33.9547
        unit: m
        printed: 111.4 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-3)
      y:
        value: 0.6096
        unit: m
        printed: 2.0 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-3)
      heading:
        value: -4.0
        unit: deg
        printed: -4.0 deg
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-3)
  v2:
    impact:
      x:
        value: 7.5895
        unit: m
        printed: 24.9 ft
        source: DAY2004
        at: 'Fig. 9 (VC-3 = RICSAC 3), p.12 X panel (0-250 ft axis, 2.24 ft/pt: coarse); t=0 intercept of the dashed/dotted vehicle-2
          curves (fill fragments), right axis'
        uncertainty: 0.24384
      y:
        value: 3.6271
        unit: m
        printed: 11.9 ft
        source: DAY2004
        at: Fig. 9 (VC-3 = RICSAC 3), p.12 Y panel; t=0 intercept of the dashed/dotted vehicle-2 curves (fill fragments), right axis
        uncertainty: 0.06096
      heading:
        value: 10.1
        unit: deg
        printed: 10.1 deg
        source: DAY2004
        at: Fig. 9 (VC-3 = RICSAC 3), p.12 heading panel; t=0 intercept of the dashed/dotted vehicle-2 curves (fill fragments), right
          axis
        uncertainty: 0.2
      speed:
        value: 0.0
        unit: m/s
        printed: 0.0 mph
        source: DAY2004
        at: Table 3 / text
    rest:
      x:
        value: 55.3212
        unit: m
        printed: 181.5 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-3)
      y:
        value: -1.9202
        unit: m
        printed: -6.3 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-3)
      heading:
        value: -19.0
        unit: deg
        printed: -19.0 deg
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-3)
  checks:
    day_table8_impact_to_rest_distance: Table 8 implies L_act,1 in [100.0, 105.6] ft, L_act,2 in [148.3, 164.0] ft; extracted impact
      states give 103.3 and 157.7 ft.
    outline_gap_crash3_default_rectangles: +0.7 ft
  simon:
    rest:
      v1:
        x:
          value: 34.1071
          unit: m
          printed: 111.9 ft
          source: DAY2004
          at: Table 7
        y:
          value: 0.3658
          unit: m
          printed: 1.2 ft
          source: DAY2004
          at: Table 7
        heading:
          value: -7.9
          unit: deg
          printed: -7.9 deg
          source: DAY2004
          at: Table 7
      v2:
        x:
          value: 54.7116
          unit: m
          printed: 179.5 ft
          source: DAY2004
          at: Table 7
        y:
          value: -1.9812
          unit: m
          printed: -6.5 ft
          source: DAY2004
          at: Table 7
        heading:
          value: -40.0
          unit: deg
          printed: -40.0 deg
          source: DAY2004
          at: Table 7
    table8:
      source: DAY2004
      at: Table 8
      v1_range_pct: 0.9
      v1_range_ft: 0.9
      v2_range_pct: 1.3
      v2_range_ft: 2.0
      v1_heading_deg: -3.9
      v2_heading_deg: -21.0
      v1_dv_pct: -14.9
      v2_dv_pct: -23.4
    delta_v:
      v1:
        value: 3.4422
        unit: m/s
        printed: 7.7 mph
        source: DAY2004
        at: Table 7
      v2:
        value: 5.2751
        unit: m/s
        printed: 11.8 mph
        source: DAY2004
        at: Table 7
  edsmac4:
    rest:
      v1:
        x:
          value: 34.991
          unit: m
          printed: 114.8 ft
          source: DAY2004
          at: Table 7
        y:
          value: 1.0668
          unit: m
          printed: 3.5 ft
          source: DAY2004
          at: Table 7
        heading:
          value: -5.9
          unit: deg
          printed: -5.9 deg
          source: DAY2004
          at: Table 7
      v2:
        x:
          value: 54.925
          unit: m
          printed: 180.2 ft
          source: DAY2004
          at: Table 7
        y:
          value: -2.4689
          unit: m
          printed: -8.1 ft
          source: DAY2004
          at: Table 7
        heading:
          value: -35.7
          unit: deg
          printed: -35.7 deg
          source: DAY2004
          at: Table 7
    table8:
      source: DAY2004
      at: Table 8
      v1_range_pct: 3.6
      v1_range_ft: 3.7
      v2_range_pct: 1.4
      v2_range_ft: 2.2
      v1_heading_deg: -1.9
      v2_heading_deg: -16.7
      v1_dv_pct: 3.2
      v2_dv_pct: 0.6
    delta_v:
      v1:
        value: 4.4257
        unit: m/s
        printed: 9.9 mph
        source: DAY2004
        at: Table 7
      v2:
        value: 6.9291
        unit: m/s
        printed: 15.5 mph
        source: DAY2004
        at: Table 7
study_b:
  source: BOGDANOVIC
  at: Table 1
  v1:
    collision_velocity_test:
      value: 9.5
      unit: m/s
      printed: 34.2 km/h
    collision_velocity_vc:
      value: 10.0
      unit: m/s
      printed: 36.0 km/h
    post_collision_velocity_test:
      value: 5.222222
      unit: m/s
      printed: 18.8 km/h
    post_collision_velocity_vc:
      value: 5.861111
      unit: m/s
      printed: 21.1 km/h
    delta_v_test:
      value: 4.25
      unit: m/s
      printed: 15.3 km/h
    delta_v_vc:
      value: 4.194444
      unit: m/s
      printed: 15.1 km/h
  v2: null
  restitution_kr: 0.11
  friction: 0.46
  note: Kr and friction are the Virtual CRASH values ('no test data available')
use:
  statistics: true
  why: no known data conflict that invalidates the test
sources:
  BOGDANOVIC: Bogdanovic, V., Milutinovic, N., Kostic, S., Ruskic, N. 'Research of the influences of input parameters on the result
    of vehicles collision simulation', Promet - Traffic & Transportation (accepted 2011, approved 2012).
  BRACH1987: 'Brach, R.M. (1987) ''Energy Loss in Vehicle Collisions'', SAE 871993 (Table 1: e and mu from the least-squares fit of
    Brach 1983, SAE 830468).'
  DAY2004: Day, T.D. (2004) 'Validation of the SIMON Model for Vehicle Handling and Collision Simulation - Comparison of Results with
    Experiments and Other Models', SAE 2004-01-1207.
  NEADES2011: Neades, J.G.J. (2011) 'Developments in Road Vehicle Crush Analysis for Forensic Collision Investigation', PhD thesis,
    De Montfort University. Appendix D reproduces the RICSAC data of Jones & Baum (1978) as shipped with EDCRASH.
  VOSSOU2018: Vossou, C.G., Koulocheris, D.V. (2018) 'A computational model for the reconstruction of vehicle collisions', Mobility
    & Vehicle Mechanics 44(3):27-42, doi:10.24874/mvm.2018.44.03.03.
notes:
- 'Pinto stationary. Diagram: Smith & Noga Fig. 15; Summary Form p. 2-38; Crash Test Summary p. 9-4; Vehicle Test Weights p. 9-21 (per
  VC_R3). VC_R3: scale tool aligned to the diagram''s embedded 9 m bar but set to 31.5 ft (known diagram scale error).'
