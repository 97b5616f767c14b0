schema: crashrecon-validation-ricsac/1
test: 6
title: 'RICSAC 6: 60 deg front to side, 1974 Chevrolet Chevelle Malibu / 1975 Volkswagen Rabbit'
configuration:
  group: front_to_side_60
  printed: 60 deg front to side
  source: NEADES2011
  at: Table 5.6
vehicles:
  v1:
    name: 1974 Chevrolet Chevelle Malibu
    model: ricsac-chevelle-1974
    model_note: 'named: 1974 Chevrolet Chevelle Malibu (DAY2004 Table 3)'
    mass:
      value: 1950.0
      unit: kg
      printed: 1950 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 4703.0
      unit: kg m^2
      printed: 4703 kg m^2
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
      face_note: 'vehicle 1''s front strikes vehicle 2''s right side: the configuration (NEADES2011 Table 5.6) names the faces; the
        side follows from the impact geometry (Day 2004 Figs. 10-11 positions, mapped as in geometry notes: the struck car is hit on
        its right side, consistent with the positive vehicle-2 PDOFs of NEADES2011 Table 5.8) and from VOSSOU2018 Table 1/2 (vehicle
        1 arrives from vehicle 2''s right)'
      length_L:
        value: 1.38
        unit: m
        printed: 138 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.25
        unit: m
        printed: 25 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.01
        - 0.01
        - 0.03
        - 0.04
        - 0.04
        - 0.06
        unit: m
        printed: 1, 1, 3, 4, 4, 6 cm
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
      at: Table 3; DAY1987 EDCRASH sample 'RICSAC Case No. 6 Chevelle vs Rabbit'
    delta_v:
      brach_smith_2002:
        value: 4.11
        unit: m/s
        printed: 4.11 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 4.07
        unit: m/s
        printed: 4.07 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 4.12
        unit: m/s
        printed: 4.12 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
      day_2004:
        value: 4.1128
        unit: m/s
        printed: 9.2 mph
        source: DAY2004
        at: 'Table 7 Experiment row (VC-8); source per Day: Brach & Smith 2002'
    impact_speed_sources:
      neades2011_measured:
        value: 9.6
        unit: m/s
        printed: 9.6 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 9.61
        unit: m/s
        printed: 9.61 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      day2004:
        value: 9.5979
        unit: m/s
        printed: 21.47 mph
        source: DAY2004
        at: Table 3 / test description
    impact_speed:
      value: 9.61
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources; Day 2004 prints 21.47 mph (9.60 m/s)'
  v2:
    name: 1975 Volkswagen Rabbit
    model: ricsac-rabbit-1975
    model_note: 'named: 1975 Volkswagen Rabbit (DAY2004 Table 3)'
    mass:
      value: 1190.0
      unit: kg
      printed: 1190 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 2263.0
      unit: kg m^2
      printed: 2263 kg m^2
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
      face: right
      face_note: 'vehicle 1''s front strikes vehicle 2''s right side: the configuration (NEADES2011 Table 5.6) names the faces; the
        side follows from the impact geometry (Day 2004 Figs. 10-11 positions, mapped as in geometry notes: the struck car is hit on
        its right side, consistent with the positive vehicle-2 PDOFs of NEADES2011 Table 5.8) and from VOSSOU2018 Table 1/2 (vehicle
        1 arrives from vehicle 2''s right)'
      length_L:
        value: 1.96
        unit: m
        printed: 196 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: -0.08
        unit: m
        printed: -8 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.1
        - 0.3
        - 0.45
        - 0.49
        - 0.43
        - 0.21
        unit: m
        printed: 10, 30, 45, 49, 43, 21 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      stiffness_A:
        value: 24600.0
        unit: N/m
        printed: 246 N/cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
      stiffness_B:
        value: 460000.0
        unit: N/m^2
        printed: 46 N/cm^2
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
    name_source:
      source: DAY2004
      at: Table 3
    delta_v:
      brach_smith_2002:
        value: 6.53
        unit: m/s
        printed: 6.53 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 6.39
        unit: m/s
        printed: 6.39 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 6.58
        unit: m/s
        printed: 6.58 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
      day_2004:
        value: 6.5268
        unit: m/s
        printed: 14.6 mph
        source: DAY2004
        at: 'Table 7 Experiment row (VC-8); source per Day: Brach & Smith 2002'
    impact_speed_sources:
      neades2011_measured:
        value: 9.6
        unit: m/s
        printed: 9.6 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 9.536
        unit: m/s
        printed: 9.536 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      day2004:
        value: 9.5979
        unit: m/s
        printed: 21.47 mph
        source: DAY2004
        at: Table 3 / test description
    impact_speed:
      value: 9.536
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources; Day 2004 prints 21.47 mph (9.60 m/s)'
measured_velocities:
  frame: vossou2018
  v1:
    initial:
      value:
      - -9.61
      - 0.0
      - 0.0
      unit: m/s, m/s, rad/s
      printed: -9.61, 0.0 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -5.69
      - 1.26
      - -0.52
      unit: m/s, m/s, rad/s
      printed: -5.69, 1.26 m/s, -0.52 rad/s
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
      - 4.66
      - 8.32
      - 0.0
      unit: m/s, m/s, rad/s
      printed: 4.66, 8.32 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -1.28
      - 5.49
      - -3.14
      unit: m/s, m/s, rad/s
      printed: -1.28, 5.49 m/s, -3.14 rad/s
      source: VOSSOU2018
      at: Table 1
    axis_angle_theta:
      value: 60.0
      unit: deg
      printed: 60.0 deg
      source: VOSSOU2018
      at: Table 2
      note: angle of the vehicle axis to global x, modulo 180 deg
  crush_surface_angle_Gamma:
    value: -30.0
    unit: deg
    printed: -30.0 deg
    source: VOSSOU2018
    at: Table 2
    note: crush surface at angle Gamma to the y axis
brach1987:
  restitution_e:
    value: 0.0
    unit: '1'
    printed: '0.0'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
  impulse_ratio_mu:
    value: 0.824
    unit: '1'
    printed: '0.824'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '824'
  initial_system_energy:
    value: 144123.4479
    unit: J
    printed: 106300 ft-lb
    source: BRACH1987
    at: Table 1
  experimental_energy_loss:
    value: 79924.1122
    unit: J
    printed: 58949 ft-lb
    source: BRACH1987
    at: Table 1
vossou2018_pim_errors:
  what: errors (PIM minus measured) of the separation velocities of Vossou & Koulocheris' least-squares PIM reconstruction with the
    initial velocities known (their FC1)
  v1:
    value:
    - -0.61
    - -0.47
    - 1.52
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
  v2:
    value:
    - 1.48
    - 1.53
    - -1.1
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
day2004:
  frame: day2004
  day_id: VC-8
  sim_start_is_impact: true
  note: 'Acceleration pulses (Fig. 11 bottom) start at t = 0-0.01 s: t=0 state = impact state.'
  v1:
    impact:
      x:
        value: 0.3353
        unit: m
        printed: 1.1 ft
        source: DAY2004
        at: Fig. 11 (VC-8 = RICSAC 6), p.14 left X panel; vector start point (t=0) of the solid SIMON and EDSMAC4 curves, left axis
        uncertainty: 0.042672
      y:
        value: -0.0061
        unit: m
        printed: -0.02 ft
        source: DAY2004
        at: Fig. 11 (VC-8 = RICSAC 6), p.14 left Y panel; vector start point (t=0) of the solid SIMON and EDSMAC4 curves, left axis
        uncertainty: 0.009144
      heading:
        value: 0.0
        unit: deg
        printed: 0.0 deg
        source: DAY2004
        at: Fig. 11 (VC-8 = RICSAC 6), p.14 left heading panel; vector start point (t=0) of the solid SIMON and EDSMAC4 curves, left
          axis
        uncertainty: 0.05
      speed:
        value: 9.6158
        unit: m/s
        printed: 21.51 mph
        source: DAY2004
        at: 'Fig. 11 (VC-8 = RICSAC 6), p.14 left velocity panel t=0 (Day: 21.47 mph)'
        uncertainty: 0.022352
    rest:
      x:
        value: 18.288
        unit: m
        printed: 60.0 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-8)
      y:
        value: 3.3528
        unit: m
        printed: 11.0 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-8)
      heading:
        value: 15.0
        unit: deg
        printed: 15.0 deg
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-8)
  v2:
    impact:
      x:
        value: 3.7186
        unit: m
        printed: 12.2 ft
        source: DAY2004
        at: Fig. 11 (VC-8 = RICSAC 6), p.14 left X panel; t=0 intercept of the dashed/dotted vehicle-2 curves (fill fragments), right
          axis
        uncertainty: 0.04572
      y:
        value: 0.3475
        unit: m
        printed: 1.14 ft
        source: DAY2004
        at: Fig. 11 (VC-8 = RICSAC 6), p.14 left Y panel; t=0 intercept of the dashed/dotted vehicle-2 curves (fill fragments), right
          axis
        uncertainty: 0.048768
      heading:
        value: 120.2
        unit: deg
        printed: 120.2 deg
        source: DAY2004
        at: Fig. 11 (VC-8 = RICSAC 6), p.14 left heading panel (2.7 deg/pt axis); t=0 intercept of the dashed/dotted vehicle-2 curves
          (fill fragments), right axis
        uncertainty: 0.7
      speed:
        value: 9.5667
        unit: m/s
        printed: 21.4 mph
        source: DAY2004
        at: 'Fig. 11 (VC-8 = RICSAC 6), p.14 left velocity panel (Day: 21.47 mph)'
        uncertainty: 0.089408
    rest:
      x:
        value: 6.096
        unit: m
        printed: 20.0 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-8)
      y:
        value: 6.4008
        unit: m
        printed: 21.0 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-8)
      heading:
        value: 242.0
        unit: deg
        printed: 242.0 deg
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-8)
  checks:
    day_table8_impact_to_rest_distance: Table 8 implies L_act,1 in [59.39, 61.03] ft, L_act,2 in [21.31, 21.76] ft; extracted impact
      states give 59.92 and 21.3 ft.
    outline_gap_crash3_default_rectangles: -1.3 ft (the App. D subcompact default outline is larger than a real Rabbit)
  simon:
    rest:
      v1:
        x:
          value: 18.288
          unit: m
          printed: 60.0 ft
          source: DAY2004
          at: Table 7
        y:
          value: 3.3833
          unit: m
          printed: 11.1 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 13.2
          unit: deg
          printed: 13.2 deg
          source: DAY2004
          at: Table 7
      v2:
        x:
          value: 4.2977
          unit: m
          printed: 14.1 ft
          source: DAY2004
          at: Table 7
        y:
          value: 6.6142
          unit: m
          printed: 21.7 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 235.3
          unit: deg
          printed: 235.3 deg
          source: DAY2004
          at: Table 7
    table8:
      source: DAY2004
      at: Table 8
      v1_range_pct: 0.2
      v1_range_ft: 0.1
      v2_range_pct: 27.4
      v2_range_ft: 5.9
      v1_heading_deg: -1.8
      v2_heading_deg: -6.7
      v1_dv_pct: 3.3
      v2_dv_pct: -10.3
    delta_v:
      v1:
        value: 4.2469
        unit: m/s
        printed: 9.5 mph
        source: DAY2004
        at: Table 7
      v2:
        value: 5.8562
        unit: m/s
        printed: 13.1 mph
        source: DAY2004
        at: Table 7
  edsmac4:
    rest:
      v1:
        x:
          value: 16.4897
          unit: m
          printed: 54.1 ft
          source: DAY2004
          at: Table 7
        y:
          value: 3.1699
          unit: m
          printed: 10.4 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 13.1
          unit: deg
          printed: 13.1 deg
          source: DAY2004
          at: Table 7
      v2:
        x:
          value: 6.4922
          unit: m
          printed: 21.3 ft
          source: DAY2004
          at: Table 7
        y:
          value: 7.6505
          unit: m
          printed: 25.1 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 225.7
          unit: deg
          printed: 225.7 deg
          source: DAY2004
          at: Table 7
    table8:
      source: DAY2004
      at: Table 8
      v1_range_pct: 9.8
      v1_range_ft: 5.9
      v2_range_pct: 20.0
      v2_range_ft: 4.3
      v1_heading_deg: -1.9
      v2_heading_deg: -16.3
      v1_dv_pct: 17.4
      v2_dv_pct: 13.7
    delta_v:
      v1:
        value: 4.828
        unit: m/s
        printed: 10.8 mph
        source: DAY2004
        at: Table 7
      v2:
        value: 7.4209
        unit: m/s
        printed: 16.6 mph
        source: DAY2004
        at: Table 7
virtual_crash_study_a:
  source: SCURLOCK
  colm_speed_pct_diff:
    v1: -5.565
    v2: -15.275
    at: Table 1 (COLM %-difference from the true initial speed)
  restitution: 0.09
  friction: 0.65
  coefficients_at: Table 2
  table3:
    v1:
      rest_displacement_pct: 0.29
      yaw_error_pct_of_360: -1.043
      initial_speed_pct_diff: 2.934
      delta_v_pct_diff: -4.663
      pdof_diff_pct_of_360: -3.398
    v2:
      rest_displacement_pct: 0.695
      yaw_error_pct_of_360: -0.155
      initial_speed_pct_diff: -7.969
      delta_v_pct_diff: -0.562
      pdof_diff_pct_of_360: -3.875
  table3_at: Table 3
  note: a -2.7 deg post-impact steer angle was needed on vehicle 1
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
  SCURLOCK: Scurlock, B. 'Reconstruction of 60 deg Front-to-Side Staged Collisions with the Virtual CRASH Software Application' (Virtual
    CRASH on RICSAC 1, 2, 6, 7).
  VOSSOU2018: Vossou, C.G., Koulocheris, D.V. (2018) 'A computational model for the reconstruction of vehicle collisions', Mobility
    & Vehicle Mechanics 44(3):27-42, doi:10.24874/mvm.2018.44.03.03.
notes:
- 'DAY1987 prints an EDCRASH sample case ''RICSAC Case No. 6, Chevelle vs Rabbit'' (OCR-quality figure): momentum delta-V 14.3 mph (V1)
  / 23.5 mph (V2); damage delta-V 15.2 / 24.9 mph; impact speed V2 25.3 mph, V1 illegible (24.0 or 24.8 mph). These are EDCRASH outputs,
  not test data.'
- SCURLOCK covers this test.
