schema: crashrecon-validation-ricsac/1
test: 2
title: 'RICSAC 2: 60 deg front to side, 1974 Chevrolet Chevelle (Malibu) / 1974 Ford Pinto'
configuration:
  group: front_to_side_60
  printed: 60 deg front to side
  source: NEADES2011
  at: Table 5.6
vehicles:
  v1:
    name: 1974 Chevrolet Chevelle (Malibu)
    model: ricsac-chevelle-1974
    model_note: 'named: 1974 Chevrolet Chevelle (Malibu) (DAY2004 Table 3)'
    mass:
      value: 2096.0
      unit: kg
      printed: 2096 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 5054.0
      unit: kg m^2
      printed: 5054 kg m^2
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
        value: 1.92
        unit: m
        printed: 192 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.0
        unit: m
        printed: 0 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.01
        - 0.06
        - 0.09
        - 0.18
        - 0.3
        - 0.42
        unit: m
        printed: 1, 6, 9, 18, 30, 42 cm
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
      at: 'Table 3 / text: 1974 Chev Chevelle / Chevrolet Malibu (31.53 mph)'
    delta_v:
      day_2004:
        value: 8.7173
        unit: m/s
        printed: 19.5 mph
        source: DAY2004
        at: 'Table 7 Experiment row (VC-7); source per Day: McHenry RICSAC-97'
    impact_speed_sources:
      neades2011_measured:
        value: 14.0
        unit: m/s
        printed: 14.0 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      day2004:
        value: 14.0952
        unit: m/s
        printed: 31.53 mph
        source: DAY2004
        at: Table 3 / test description
    impact_speed:
      value: 14.0952
      unit: m/s
      chosen: day2004
      why: no VOSSOU2018 data for test 2 (accelerometers failed); Day 2004 text value (the source of the impact geometry); NEADES2011
        prints 14.0 m/s
  v2:
    name: 1974 Ford Pinto
    model: ricsac-pinto-1974
    model_note: 'named: 1974 Ford Pinto (DAY2004 Table 3)'
    mass:
      value: 1397.0
      unit: kg
      printed: 1397 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 2658.0
      unit: kg m^2
      printed: 2658 kg m^2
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
        value: 3.01
        unit: m
        printed: 301 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.35
        unit: m
        printed: 35 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.17
        - 0.58
        - 0.6
        - 0.54
        - 0.25
        - 0.0
        unit: m
        printed: 17, 58, 60, 54, 25, 0 cm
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
      day_2004:
        value: 11.5336
        unit: m/s
        printed: 25.8 mph
        source: DAY2004
        at: 'Table 7 Experiment row (VC-7); source per Day: McHenry RICSAC-97'
    impact_speed_sources:
      neades2011_measured:
        value: 14.0
        unit: m/s
        printed: 14.0 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      day2004:
        value: 14.0952
        unit: m/s
        printed: 31.53 mph
        source: DAY2004
        at: Table 3 / test description
    impact_speed:
      value: 14.0952
      unit: m/s
      chosen: day2004
      why: no VOSSOU2018 data for test 2 (accelerometers failed); Day 2004 text value (the source of the impact geometry); NEADES2011
        prints 14.0 m/s
day2004:
  frame: day2004
  day_id: VC-7
  sim_start_is_impact: false
  note: Day started both simulations about 0.12-0.14 s BEFORE contact (vehicles ~9 ft apart at t=0 with CRASH3-default outlines). The
    impact (first-contact) state is therefore derived by straight-line propagation of the t=0 state (constant speed; pre-contact curves
    are straight lines) to the contact-onset time read from the acceleration curves (Fig. 10 bottom panel).
  v1:
    impact:
      x:
        value: -3.0084
        unit: m
        printed: -9.87 ft
        source: DAY2004
        at: 'derived: t0 state + 0.142 s x (40.08, -23.17) ft/s (SIMON contact onset)'
        uncertainty: 0.0762
        derived: true
      y:
        value: 2.161
        unit: m
        printed: 7.09 ft
        source: DAY2004
        at: derived as above
        uncertainty: 0.04572
        derived: true
      heading:
        value: -30.0
        unit: deg
        printed: -30.0 deg
        source: DAY2004
        at: Fig. 10 (VC-7 = RICSAC 2), p.13
        uncertainty: 0.25
      speed:
        value: 14.1131
        unit: m/s
        printed: 31.57 mph
        source: DAY2004
        at: 'Fig. 10 (VC-7 = RICSAC 2), p.13 velocity panel t=0 (Day text: 31.53 mph)'
        uncertainty: 0.049174
    rest:
      x:
        value: 3.3528
        unit: m
        printed: 11.0 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-7)
      y:
        value: 2.8651
        unit: m
        printed: 9.4 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-7)
      heading:
        value: 55.0
        unit: deg
        printed: 55.0 deg
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-7)
  v2:
    impact:
      x:
        value: 0.0213
        unit: m
        printed: 0.07 ft
        source: DAY2004
        at: derived (Pinto moves along +Y)
        uncertainty: 0.048768
        derived: true
      y:
        value: -0.7254
        unit: m
        printed: -2.38 ft
        source: DAY2004
        at: 'derived: SIMON t0 Y + 0.142 s x 46.30 ft/s'
        uncertainty: 0.09144
        derived: true
      heading:
        value: 90.15
        unit: deg
        printed: 90.15 deg
        source: DAY2004
        at: Fig. 10 (VC-7 = RICSAC 2), p.13
        uncertainty: 0.3
      speed:
        value: 14.1131
        unit: m/s
        printed: 31.57 mph
        source: DAY2004
        at: 'Fig. 10 (VC-7 = RICSAC 2), p.13 velocity panel (Day text: 31.53 mph)'
        uncertainty: 0.089408
    rest:
      x:
        value: 7.1933
        unit: m
        printed: 23.6 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-7)
      y:
        value: 3.81
        unit: m
        printed: 12.5 ft
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-7)
      heading:
        value: 134.0
        unit: deg
        printed: 134.0 deg
        source: DAY2004
        at: Table 7 (Experiment row), p.15 (VC-7)
  checks:
    day_table8_impact_to_rest_distance: Day defines range-% with L_act = distance from the IMPACT coordinate to the measured rest. Table
      8 (SIMON and EDSMAC4 rows, with rounding) implies L_act,1 in [20.73, 21.28] ft and L_act,2 in [27.27, 28.83] ft. The derived SIMON-contact
      impact state gives 20.99 and 27.84 ft (inside); the t=0 state gives 26.58 / 31.84 ft (outside); the EDSMAC4-contact state gives
      21.90 ft for the Chevelle (just outside). Along the straight pre-impact paths the Chevelle satisfies Table 8 for t in [0.134,
      0.149] s.
    outline_gap_crash3_default_rectangles: 'SIMON-contact state: -0.8 ft (slight overlap); EDSMAC4-contact state: +0.1 ft; t=0: +9.1
      ft.'
  simon:
    rest:
      v1:
        x:
          value: 3.1394
          unit: m
          printed: 10.3 ft
          source: DAY2004
          at: Table 7
        y:
          value: 4.2367
          unit: m
          printed: 13.9 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 48.4
          unit: deg
          printed: 48.4 deg
          source: DAY2004
          at: Table 7
      v2:
        x:
          value: 6.797
          unit: m
          printed: 22.3 ft
          source: DAY2004
          at: Table 7
        y:
          value: 3.9624
          unit: m
          printed: 13.0 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 148.8
          unit: deg
          printed: 148.8 deg
          source: DAY2004
          at: Table 7
    table8:
      source: DAY2004
      at: Table 8
      v1_range_pct: 21.9
      v1_range_ft: 4.6
      v2_range_pct: 5.0
      v2_range_ft: 1.4
      v1_heading_deg: -6.6
      v2_heading_deg: 14.8
      v1_dv_pct: 17.9
      v2_dv_pct: 3.5
    delta_v:
      v1:
        value: 10.2819
        unit: m/s
        printed: 23.0 mph
        source: DAY2004
        at: Table 7
      v2:
        value: 11.936
        unit: m/s
        printed: 26.7 mph
        source: DAY2004
        at: Table 7
  edsmac4:
    rest:
      v1:
        x:
          value: 2.5298
          unit: m
          printed: 8.3 ft
          source: DAY2004
          at: Table 7
        y:
          value: 3.3528
          unit: m
          printed: 11.0 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 46.4
          unit: deg
          printed: 46.4 deg
          source: DAY2004
          at: Table 7
      v2:
        x:
          value: 6.5532
          unit: m
          printed: 21.5 ft
          source: DAY2004
          at: Table 7
        y:
          value: 3.5662
          unit: m
          printed: 11.7 ft
          source: DAY2004
          at: Table 7
        heading:
          value: 135.0
          unit: deg
          printed: 135.0 deg
          source: DAY2004
          at: Table 7
    table8:
      source: DAY2004
      at: Table 8
      v1_range_pct: 14.8
      v1_range_ft: 3.1
      v2_range_pct: 8.2
      v2_range_ft: 2.3
      v1_heading_deg: -8.6
      v2_heading_deg: 1.0
      v1_dv_pct: 60.5
      v2_dv_pct: 21.3
    delta_v:
      v1:
        value: 13.9924
        unit: m/s
        printed: 31.3 mph
        source: DAY2004
        at: Table 7
      v2:
        value: 13.9924
        unit: m/s
        printed: 31.3 mph
        source: DAY2004
        at: Table 7
virtual_crash_study_a:
  source: SCURLOCK
  colm_speed_pct_diff:
    v1: 8.847
    v2: -9.886
    at: Table 1 (COLM %-difference from the true initial speed)
  restitution: 0.08
  friction: 1.0
  coefficients_at: Table 2
  table3:
    v1:
      rest_displacement_pct: 3.327
      yaw_error_pct_of_360: 1.06
      initial_speed_pct_diff: 8.357
      delta_v_pct_diff: 12.277
      pdof_diff_pct_of_360: -3.286
    v2:
      rest_displacement_pct: 3.099
      yaw_error_pct_of_360: -0.225
      initial_speed_pct_diff: 3.777
      delta_v_pct_diff: 22.605
      pdof_diff_pct_of_360: -0.48
  table3_at: Table 3
use:
  statistics: true
  why: no known data conflict that invalidates the test
sources:
  DAY2004: Day, T.D. (2004) 'Validation of the SIMON Model for Vehicle Handling and Collision Simulation - Comparison of Results with
    Experiments and Other Models', SAE 2004-01-1207.
  NEADES2011: Neades, J.G.J. (2011) 'Developments in Road Vehicle Crush Analysis for Forensic Collision Investigation', PhD thesis,
    De Montfort University. Appendix D reproduces the RICSAC data of Jones & Baum (1978) as shipped with EDCRASH.
  SCURLOCK: Scurlock, B. 'Reconstruction of 60 deg Front-to-Side Staged Collisions with the Virtual CRASH Software Application' (Virtual
    CRASH on RICSAC 1, 2, 6, 7).
notes:
- Accelerometers failed (no measured delta-V in Jones & Baum); Day 2004 uses McHenry RICSAC-97 delta-V (19.5/25.8 mph).
- Day 2004 text calls it a '120 degree angled collision' (angle between headings; = 60 deg front-to-side).
- 'Diagram: Smith & Noga Fig. 6 (per VC_R2); Summary Form p. 2-11 of RICSAC Vol. II; Crash Test Summary p. 8-4 and Vehicle Test Weights
  p. 8-21 of Vol. IV (per VC_R2).'
