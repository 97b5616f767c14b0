schema: crashrecon-validation-ricsac/1
test: 1
title: 'RICSAC 1: 60 deg front to side, 1974 Chevrolet Chevelle Malibu / 1974 Ford Pinto'
configuration:
  group: front_to_side_60
  printed: 60 deg front to side
  source: NEADES2011
  at: Table 5.6
vehicles:
  v1:
    name: 1974 Chevrolet Chevelle Malibu
    model: ricsac-chevelle-1974
    model_note: 'named: 1974 Chevrolet Chevelle Malibu (VC_CH12)'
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
        value: 1.17
        unit: m
        printed: 117 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.36
        unit: m
        printed: 36 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.1
        - 0.14
        - 0.18
        - 0.26
        - 0.31
        - 0.38
        unit: m
        printed: 10, 14, 18, 26, 31, 38 cm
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
      source: VC_CH12
      at: 'page beginning: ''a 1974 Chevrolet Chevelle Malibu impacted a 1974 Ford Pinto'''
    delta_v:
      brach_smith_2002:
        value: 5.27
        unit: m/s
        printed: 5.27 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 5.5
        unit: m/s
        printed: 5.5 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 5.72
        unit: m/s
        printed: 5.72 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
    impact_speed_sources:
      neades2011_measured:
        value: 8.8
        unit: m/s
        printed: 8.8 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 8.95
        unit: m/s
        printed: 8.95 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      bogdanovic_table1:
        value: 8.861111
        unit: m/s
        printed: 31.9 km/h
        source: BOGDANOVIC
        at: Table 1 (test collision velocity)
    impact_speed:
      value: 8.95
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources'
  v2:
    name: 1974 Ford Pinto
    model: ricsac-pinto-1974
    model_note: 'named: 1974 Ford Pinto (VC_CH12)'
    mass:
      value: 1398.0
      unit: kg
      printed: 1398 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 2659.0
      unit: kg m^2
      printed: 2659 kg m^2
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
        value: 2.88
        unit: m
        printed: 288 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.55
        unit: m
        printed: 55 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.01
        - 0.3
        - 0.27
        - 0.3
        - 0.23
        - 0.1
        unit: m
        printed: 1, 30, 27, 30, 23, 10 cm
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
      source: VC_CH12
      at: same sentence
    delta_v:
      brach_smith_2002:
        value: 6.62
        unit: m/s
        printed: 6.62 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 7.55
        unit: m/s
        printed: 7.55 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 6.96
        unit: m/s
        printed: 6.96 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
    impact_speed_sources:
      neades2011_measured:
        value: 8.8
        unit: m/s
        printed: 8.8 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 8.857
        unit: m/s
        printed: 8.857 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      bogdanovic_table1:
        value: 8.861111
        unit: m/s
        printed: 31.9 km/h
        source: BOGDANOVIC
        at: Table 1 (test collision velocity)
    impact_speed:
      value: 8.857
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources'
measured_velocities:
  frame: vossou2018
  v1:
    initial:
      value:
      - -8.95
      - 0.0
      - 0.0
      unit: m/s, m/s, rad/s
      printed: -8.95, 0.0 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -3.76
      - 2.41
      - -1.57
      unit: m/s, m/s, rad/s
      printed: -3.76, 2.41 m/s, -1.57 rad/s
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
      - 4.43
      - 7.67
      - 0.0
      unit: m/s, m/s, rad/s
      printed: 4.43, 7.67 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -2.07
      - 5.17
      - 0.0
      unit: m/s, m/s, rad/s
      printed: -2.07, 5.17 m/s, 0.0 rad/s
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
    ocr: OCR '- 000'
  impulse_ratio_mu:
    value: 0.966
    unit: '1'
    printed: '0.966'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '966'
  initial_system_energy:
    value: 136802.031
    unit: J
    printed: 100900 ft-lb
    source: BRACH1987
    at: Table 1
  experimental_energy_loss:
    value: 87961.401
    unit: J
    printed: 64877 ft-lb
    source: BRACH1987
    at: Table 1
vossou2018_pim_errors:
  what: errors (PIM minus measured) of the separation velocities of Vossou & Koulocheris' least-squares PIM reconstruction with the
    initial velocities known (their FC1)
  v1:
    value:
    - 0.25
    - -1.23
    - 0.35
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
  v2:
    value:
    - 0.94
    - 0.71
    - 0.84
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
virtual_crash_study_a:
  source: SCURLOCK
  colm_speed_pct_diff:
    v1: -19.466
    v2: -15.108
    at: Table 1 (COLM %-difference from the true initial speed)
  restitution: 0.18
  friction: 1.0
  coefficients_at: Table 2
  table3:
    v1:
      rest_displacement_pct: 4.201
      yaw_error_pct_of_360: -0.123
      initial_speed_pct_diff: -9.824
      delta_v_pct_diff: 1.837
      pdof_diff_pct_of_360: -2.227
    v2:
      rest_displacement_pct: 3.752
      yaw_error_pct_of_360: -0.256
      initial_speed_pct_diff: -1.411
      delta_v_pct_diff: 10.781
      pdof_diff_pct_of_360: -0.936
  table3_at: Table 3
study_b:
  source: BOGDANOVIC
  at: Table 1
  v1:
    collision_velocity_test:
      value: 8.861111
      unit: m/s
      printed: 31.9 km/h
    collision_velocity_vc:
      value: 7.777778
      unit: m/s
      printed: 28.0 km/h
    post_collision_velocity_test:
      value: 4.916667
      unit: m/s
      printed: 17.7 km/h
    post_collision_velocity_vc:
      value: 3.111111
      unit: m/s
      printed: 11.2 km/h
    delta_v_test:
      value: 5.444444
      unit: m/s
      printed: 19.6 km/h
    delta_v_vc:
      value: 5.138889
      unit: m/s
      printed: 18.5 km/h
  v2:
    collision_velocity_test:
      value: 8.861111
      unit: m/s
      printed: 31.9 km/h
    collision_velocity_vc:
      value: 7.638889
      unit: m/s
      printed: 27.5 km/h
    post_collision_velocity_test:
      value: 5.583333
      unit: m/s
      printed: 20.1 km/h
    post_collision_velocity_vc:
      value: 5.805556
      unit: m/s
      printed: 20.9 km/h
    delta_v_test:
      value: 6.972222
      unit: m/s
      printed: 25.1 km/h
    delta_v_vc:
      value: 7.416667
      unit: m/s
      printed: 26.7 km/h
  restitution_kr: 0.18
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
  NEADES2011: Neades, J.G.J. (2011) 'Developments in Road Vehicle Crush Analysis for Forensic Collision Investigation', PhD thesis,
    De Montfort University. Appendix D reproduces the RICSAC data of Jones & Baum (1978) as shipped with EDCRASH.
  SCURLOCK: Scurlock, B. 'Reconstruction of 60 deg Front-to-Side Staged Collisions with the Virtual CRASH Software Application' (Virtual
    CRASH on RICSAC 1, 2, 6, 7).
  VC_CH12: Virtual CRASH User's Guide, Chapter 12 'Staging a Car Crash | RICSAC 1' (vcrashusa.com/guide-chapter12).
  VOSSOU2018: Vossou, C.G., Koulocheris, D.V. (2018) 'A computational model for the reconstruction of vehicle collisions', Mobility
    & Vehicle Mechanics 44(3):27-42, doi:10.24874/mvm.2018.44.03.03.
notes:
- 'VC_CH12: Virtual CRASH user''s guide reconstructs this test (t-bone style, solve for pre-impact speeds from rest positions); the
  numerical result is beyond the available page excerpt.'
- SCURLOCK covers this test (60 deg front-to-side group 1, 2, 6, 7).
