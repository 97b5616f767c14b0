schema: crashrecon-validation-ricsac/1
test: 10
title: 'RICSAC 10: 90 deg front to side, Honda Civic CVCC / 1974 Ford Torino'
configuration:
  group: front_to_side_90
  printed: 90 deg front to side
  source: NEADES2011
  at: Table 5.6
vehicles:
  v1:
    name: Honda Civic CVCC
    model: ricsac-civic-cvcc
    model_note: 'named: Honda Civic CVCC (DAY2004 Table 3)'
    mass:
      value: 1046.0
      unit: kg
      printed: 1046 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 1352.0
      unit: kg m^2
      printed: 1352 kg m^2
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      note: CRASH3 size-category value (I/m constant per class), not measured
    length:
      value: 4.06
      unit: m
      printed: 406 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      note: CRASH3 size-category default
    width:
      value: 1.54
      unit: m
      printed: 154 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      note: CRASH3 size-category default
    cg_to_front_bumper:
      value: 1.93
      unit: m
      printed: 193 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample) column 'Cg to F'
      note: CRASH3 size-category default
    cg_to_rear_bumper:
      value: 2.13
      unit: m
      printed: 213 cm
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample) column 'Cg to R'
      note: CRASH3 size-category default
    damage:
      face: front
      face_note: 'vehicle 1''s front strikes vehicle 2''s right side (configuration: NEADES2011 Table 5.6; side from VOSSOU2018 Table
        1/2: vehicle 1 arrives from vehicle 2''s right; for test 10 also Day 2004 Fig. 12 positions)'
      length_L:
        value: 1.21
        unit: m
        printed: 121 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: -0.07
        unit: m
        printed: -7 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.18
        - 0.26
        - 0.36
        - 0.23
        - 0.23
        - 0.23
        unit: m
        printed: 18, 26, 36, 23, 23, 23 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      stiffness_A:
        value: 52800.0
        unit: N/m
        printed: 528 N/cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
      stiffness_B:
        value: 320000.0
        unit: N/m^2
        printed: 32 N/cm^2
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
    delta_v:
      brach_smith_2002:
        value: 12.83
        unit: m/s
        printed: 12.83 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 15.2
        unit: m/s
        printed: 15.2 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 15.87
        unit: m/s
        printed: 15.87 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
      day_2004:
        value: 12.83
        unit: m/s
        printed: 28.7 mph
        source: DAY2004
        at: 'Table 7 Experiment row (VC-11); source per Day: Brach & Smith 2002'
    impact_speed_sources:
      neades2011_measured:
        value: 14.8
        unit: m/s
        printed: 14.8 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 14.89
        unit: m/s
        printed: 14.89 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      day2004:
        value: 14.0147
        unit: m/s
        printed: 31.35 mph
        source: DAY2004
        at: Table 3 / test description
    impact_speed:
      value: 14.89
      unit: m/s
      chosen: vossou2018_magnitude
      why: 'conflict: Day 2004 prints 31.35 mph (14.01 m/s) for both cars, NEADES2011 14.8 m/s, VOSSOU2018 14.89 m/s; BRACH1987''s initial
        system energy (352.97 kJ) with the App. D masses implies 14.9 m/s, so 14.89 m/s is used'
  v2:
    name: 1974 Ford Torino
    model: ricsac-torino-1974
    model_note: 'named: 1974 Ford Torino (DAY2004 Table 3)'
    mass:
      value: 2141.0
      unit: kg
      printed: 2141 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 5162.0
      unit: kg m^2
      printed: 5162 kg m^2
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
      face: right
      face_note: 'vehicle 1''s front strikes vehicle 2''s right side (configuration: NEADES2011 Table 5.6; side from VOSSOU2018 Table
        1/2: vehicle 1 arrives from vehicle 2''s right; for test 10 also Day 2004 Fig. 12 positions)'
      length_L:
        value: 1.35
        unit: m
        printed: 135 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 1.69
        unit: m
        printed: 169 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.23
        - 0.17
        - 0.15
        - 0.13
        - 0.11
        - 0.01
        unit: m
        printed: 23, 17, 15, 13, 11, 1 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      stiffness_A:
        value: 25100.0
        unit: N/m
        printed: 251 N/cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
      stiffness_B:
        value: 350000.0
        unit: N/m^2
        printed: 35 N/cm^2
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
    name_source:
      source: DAY2004
      at: Table 3
    delta_v:
      brach_smith_2002:
        value: 5.86
        unit: m/s
        printed: 5.86 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 5.59
        unit: m/s
        printed: 5.59 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 5.81
        unit: m/s
        printed: 5.81 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
      day_2004:
        value: 5.8562
        unit: m/s
        printed: 13.1 mph
        source: DAY2004
        at: 'Table 7 Experiment row (VC-11); source per Day: Brach & Smith 2002'
    impact_speed_sources:
      neades2011_measured:
        value: 14.8
        unit: m/s
        printed: 14.8 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 14.89
        unit: m/s
        printed: 14.89 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      day2004:
        value: 14.0147
        unit: m/s
        printed: 31.35 mph
        source: DAY2004
        at: Table 3 / test description
    impact_speed:
      value: 14.89
      unit: m/s
      chosen: vossou2018_magnitude
      why: 'conflict: Day 2004 prints 31.35 mph (14.01 m/s) for both cars, NEADES2011 14.8 m/s, VOSSOU2018 14.89 m/s; BRACH1987''s initial
        system energy (352.97 kJ) with the App. D masses implies 14.9 m/s, so 14.89 m/s is used'
measured_velocities:
  frame: vossou2018
  v1:
    initial:
      value:
      - -14.89
      - 0.0
      - 0.0
      unit: m/s, m/s, rad/s
      printed: -14.89, 0.0 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -1.55
      - 8.59
      - -5.24
      unit: m/s, m/s, rad/s
      printed: -1.55, 8.59 m/s, -5.24 rad/s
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
      - 14.89
      - 0.0
      unit: m/s, m/s, rad/s
      printed: 0.0, 14.89 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -4.44
      - 11.44
      - 1.26
      unit: m/s, m/s, rad/s
      printed: -4.44, 11.44 m/s, 1.26 rad/s
      source: VOSSOU2018
      at: Table 1
    axis_angle_theta:
      value: 90.0
      unit: deg
      printed: 90.0 deg
      source: VOSSOU2018
      at: Table 2
      note: angle of the vehicle axis to global x, modulo 180 deg
  crush_surface_angle_Gamma:
    value: 0.0
    unit: deg
    printed: 0.0 deg
    source: VOSSOU2018
    at: Table 2
    note: crush surface at angle Gamma to the y axis
brach1987:
  restitution_e:
    value: 0.419
    unit: '1'
    printed: '0.419'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '-419' read as .419
  impulse_ratio_mu:
    value: 0.59
    unit: '1'
    printed: '0.59'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '-590' read as .590
  initial_system_energy:
    value: 352973.6447
    unit: J
    printed: 260340 ft-lb
    source: BRACH1987
    at: Table 1
  experimental_energy_loss:
    value: 136598.6583
    unit: J
    printed: 100750 ft-lb
    source: BRACH1987
    at: Table 1
vossou2018_pim_errors:
  what: errors (PIM minus measured) of the separation velocities of Vossou & Koulocheris' least-squares PIM reconstruction with the
    initial velocities known (their FC1)
  v1:
    value:
    - 1.5
    - 0.33
    - -1.13
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
  v2:
    value:
    - 1.35
    - -0.61
    - -1.09
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
day2004:
  frame: day2004
  day_id: VC-11
  sim_start_is_impact: true
  note: 'Acceleration pulses (Fig. 12 bottom) start at t = 0.005 (EDSMAC4) - 0.015 s (SIMON): t=0 state = impact state within <0.7 ft
    of travel.'
  v1:
    impact:
      x:
        value: -0.1524
        unit: m
        printed: -0.5 ft
        source: DAY2004
        at: Fig. 12 (VC-11 = RICSAC 10), p.14 right X panel; vector start point (t=0) of the solid SIMON and EDSMAC4 curves, left axis
        uncertainty: 0.01524
      y:
        value: 0.0091
        unit: m
        printed: 0.03 ft
        source: DAY2004
        at: Fig. 12 (VC-11 = RICSAC 10), p.14 right Y panel; vector start point (t=0) of the solid SIMON and EDSMAC4 curves, left axis
        uncertainty: 0.024384
      heading:
        value: -0.1
        unit: deg
        printed: -0.1 deg
        source: DAY2004
        at: Fig. 12 (VC-11 = RICSAC 10), p.14 right heading panel; vector start point (t=0) of the solid SIMON and EDSMAC4 curves, left
          axis
        uncertainty: 0.45
      speed:
        value: 14.0326
        unit: m/s
        printed: 31.39 mph
        source: DAY2004
        at: 'Fig. 12 (VC-11 = RICSAC 10), p.14 right velocity panel t=0 (Day: 31.35 mph)'
        uncertainty: 0.035763
    rest:
      x:
        value: 1.524
        unit: m
        printed: 5.0 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-11)
      y:
        value: 13.1064
        unit: m
        printed: 43.0 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-11)
      heading:
        value: 87.0
        unit: deg
        printed: 87.0 deg
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-11)
  v2:
    impact:
      x:
        value: 2.5756
        unit: m
        printed: 8.45 ft
        source: DAY2004
        at: Fig. 12 (VC-11 = RICSAC 10), p.14 right X panel; t=0 intercept of the dashed/dotted vehicle-2 curves (fill fragments), right
          axis. Day Table 8 (EDSMAC4 264.2 % = 22.2 ft) implies |X_rest - X_imp| = 8.38-8.42 ft with X_rest = 0.0
        uncertainty: 0.073152
      y:
        value: -1.7678
        unit: m
        printed: -5.8 ft
        source: DAY2004
        at: Fig. 12 (VC-11 = RICSAC 10), p.14 right Y panel (1.6 ft/pt axis); t=0 intercept of the dashed/dotted vehicle-2 curves (fill
          fragments), right axis
        uncertainty: 0.16764
      heading:
        value: 90.4
        unit: deg
        printed: 90.4 deg
        source: DAY2004
        at: Fig. 12 (VC-11 = RICSAC 10), p.14 right heading panel; t=0 intercept of the dashed/dotted vehicle-2 curves (fill fragments),
          right axis
        uncertainty: 0.7
      speed:
        value: 13.9476
        unit: m/s
        printed: 31.2 mph
        source: DAY2004
        at: 'Fig. 12 (VC-11 = RICSAC 10), p.14 right velocity panel (Day: 31.35 mph)'
        uncertainty: 0.134112
    rest:
      x:
        value: 0.0
        unit: m
        printed: 0.0 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-11)
      y:
        value: 30.3276
        unit: m
        printed: 99.5 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-11)
      heading:
        value: 128.5
        unit: deg
        printed: 128.5 deg
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-11)
      note: 'NOT a free rest: the Torino struck a power transformer box after ~100 ft; Day: "VC-11 terminated at Veh 2 impact w/ transformer
        box at Y=99.5 ft". The figures plot simulations continued past this point.'
  checks:
    day_table8_impact_to_rest_distance: 'Table 8 implies L_act,1 in [42.15, 44.54] ft (extracted: 43.32 ft) and, for the Torino, an
      X-only distance of 8.38-8.42 ft (extracted X_imp 8.45 ft).'
    damage_offset: Honda CG path (Y=0) passes 5.8 ft (1.77 m) ahead of the Torino CG; Neades App. D gives the Torino damage-centre offset
      D = 169 cm.
    outline_gap_crash3_default_rectangles: -0.6 ft
  simon:
    rest:
      v1:
        x:
          value: 2.0422
          unit: m
          printed: 6.7 ft
          source: DAY2004
          at: Table 7
        y:
          value: 13.6855
          unit: m
          printed: 44.9 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 99.8
          unit: deg
          printed: 99.8 deg
          source: DAY2004
          at: Table 7
      v2:
        x:
          value: -0.2438
          unit: m
          printed: -0.8 ft
          source: DAY2004
          at: Table 7
        y:
          value: 30.3276
          unit: m
          printed: 99.5 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 102.3
          unit: deg
          printed: 102.3 deg
          source: DAY2004
          at: Table 7
    table8:
      source: DAY2004
      at: Table 8
      v1_range_pct: 6.0
      v1_range_ft: 2.6
      v2_range_pct: -9.5
      v2_range_ft: -0.8
      v1_heading_deg: 12.8
      v2_heading_deg: -26.2
      v1_dv_pct: -1.0
      v2_dv_pct: -3.1
    delta_v:
      v1:
        value: 12.6959
        unit: m/s
        printed: 28.4 mph
        source: DAY2004
        at: Table 7
      v2:
        value: 5.6774
        unit: m/s
        printed: 12.7 mph
        source: DAY2004
        at: Table 7
  edsmac4:
    rest:
      v1:
        x:
          value: 1.4021
          unit: m
          printed: 4.6 ft
          source: DAY2004
          at: Table 7
        y:
          value: 12.7711
          unit: m
          printed: 41.9 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 98.1
          unit: deg
          printed: 98.1 deg
          source: DAY2004
          at: Table 7
      v2:
        x:
          value: 6.7666
          unit: m
          printed: 22.2 ft
          source: DAY2004
          at: Table 7
        y:
          value: 30.3276
          unit: m
          printed: 99.5 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 113.4
          unit: deg
          printed: 113.4 deg
          source: DAY2004
          at: Table 7
    table8:
      source: DAY2004
      at: Table 8
      v1_range_pct: 2.8
      v1_range_ft: 1.2
      v2_range_pct: 264.2
      v2_range_ft: 22.2
      v1_heading_deg: 11.1
      v2_heading_deg: -15.1
      v1_dv_pct: 0.7
      v2_dv_pct: 3.1
    delta_v:
      v1:
        value: 12.9195
        unit: m/s
        printed: 28.9 mph
        source: DAY2004
        at: Table 7
      v2:
        value: 6.035
        unit: m/s
        printed: 13.5 mph
        source: DAY2004
        at: Table 7
  rest_valid:
    v1: true
    v2: false
    why: 'the Torino struck a power transformer box after about 100 ft (Day 2004: ''VC-11 terminated at Veh 2 impact w/ transformer
      box at Y=99.5 ft''); its Table 7 row is the state at the box, not a free rest'
use:
  statistics: true
  why: no known data conflict that invalidates the test
sources:
  BRACH1987: 'Brach, R.M. (1987) ''Energy Loss in Vehicle Collisions'', SAE 871993 (Table 1: e and mu from the least-squares fit of
    Brach 1983, SAE 830468).'
  DAY2004: Day, T.D. (2004) 'Validation of the SIMON Model for Vehicle Handling and Collision Simulation - Comparison of Results with
    Experiments and Other Models', SAE 2004-01-1207.
  NEADES2011: Neades, J.G.J. (2011) 'Developments in Road Vehicle Crush Analysis for Forensic Collision Investigation', PhD thesis,
    De Montfort University. Appendix D reproduces the RICSAC data of Jones & Baum (1978) as shipped with EDCRASH.
  VOSSOU2018: Vossou, C.G., Koulocheris, D.V. (2018) 'A computational model for the reconstruction of vehicle collisions', Mobility
    & Vehicle Mechanics 44(3):27-42, doi:10.24874/mvm.2018.44.03.03.
notes:
- 'Speed conflict: Day 2004 gives 31.35 mph (14.01 m/s) for both vehicles; Neades Table 7.1 14.8 m/s and Vossou 14.89 m/s. Brach 1987
  initial system energy 260,340 ft-lb with App. D masses implies ~14.9 m/s, supporting 14.8-14.9 m/s.'
- Torino struck a power transformer box after ~100 ft (rest position not free).
