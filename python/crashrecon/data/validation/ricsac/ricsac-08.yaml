schema: crashrecon-validation-ricsac/1
test: 8
title: 'RICSAC 8: 90 deg front to side, vehicle 1 (unnamed intermediate car) / vehicle 2 (unnamed intermediate car)'
configuration:
  group: front_to_side_90
  printed: 90 deg front to side
  source: NEADES2011
  at: Table 5.6
vehicles:
  v1:
    name: vehicle 1 (unnamed intermediate car)
    model: ricsac-torino-1974
    model_note: 'not named; ''two intermediate vehicles'' (VOSSOU2018 sec. 2.2): the Torino record is used for the estimated geometry'
    mass:
      value: 2031.0
      unit: kg
      printed: 2031 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 4899.0
      unit: kg m^2
      printed: 4899 kg m^2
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
      face_note: 'vehicle 1''s front strikes vehicle 2''s right side (configuration: NEADES2011 Table 5.6; side from VOSSOU2018 Table
        1/2: vehicle 1 arrives from vehicle 2''s right; for test 10 also Day 2004 Fig. 12 positions)'
      length_L:
        value: 1.85
        unit: m
        printed: 185 cm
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
        - 0.07
        - 0.09
        - 0.0
        - 0.0
        - 0.0
        - 0.0
        unit: m
        printed: 7, 9, 0, 0, 0, 0 cm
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
    delta_v:
      brach_smith_2002:
        value: 6.97
        unit: m/s
        printed: 6.97 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 6.66
        unit: m/s
        printed: 6.66 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 6.99
        unit: m/s
        printed: 6.99 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
    impact_speed_sources:
      neades2011_measured:
        value: 9.2
        unit: m/s
        printed: 9.2 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 9.3
        unit: m/s
        printed: 9.3 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      bogdanovic_table1:
        value: 9.277778
        unit: m/s
        printed: 33.4 km/h
        source: BOGDANOVIC
        at: Table 1 (test collision velocity)
    impact_speed:
      value: 9.3
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources'
  v2:
    name: vehicle 2 (unnamed intermediate car)
    model: ricsac-chevelle-1974
    model_note: 'not named; ''two intermediate vehicles'' (VOSSOU2018 sec. 2.2): the Chevelle record is used for the estimated geometry'
    mass:
      value: 2136.0
      unit: kg
      printed: 2136 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 5152.0
      unit: kg m^2
      printed: 5152 kg m^2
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
        value: 2.15
        unit: m
        printed: 215 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.38
        unit: m
        printed: 38 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.16
        - 0.21
        - 0.23
        - 0.15
        - 0.11
        - 0.02
        unit: m
        printed: 16, 21, 23, 15, 11, 2 cm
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
    delta_v:
      brach_smith_2002:
        value: 4.78
        unit: m/s
        printed: 4.78 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 4.92
        unit: m/s
        printed: 4.92 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 4.92
        unit: m/s
        printed: 4.92 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
    impact_speed_sources:
      neades2011_measured:
        value: 9.2
        unit: m/s
        printed: 9.2 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 9.3
        unit: m/s
        printed: 9.3 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      bogdanovic_table1:
        value: 9.277778
        unit: m/s
        printed: 33.4 km/h
        source: BOGDANOVIC
        at: Table 1 (test collision velocity)
    impact_speed:
      value: 9.3
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources'
measured_velocities:
  frame: vossou2018
  v1:
    initial:
      value:
      - -9.3
      - 0.0
      - 0.0
      unit: m/s, m/s, rad/s
      printed: -9.3, 0.0 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -3.12
      - 3.27
      - -1.99
      unit: m/s, m/s, rad/s
      printed: -3.12, 3.27 m/s, -1.99 rad/s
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
      - 9.3
      - 0.0
      unit: m/s, m/s, rad/s
      printed: 0.0, 9.3 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -3.66
      - 6.01
      - -0.31
      unit: m/s, m/s, rad/s
      printed: -3.66, 6.01 m/s, -0.31 rad/s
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
    value: 0.079
    unit: '1'
    printed: '0.079'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '079'
  impulse_ratio_mu:
    value: 0.413
    unit: '1'
    printed: '0.413'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '413'
  initial_system_energy:
    value: 180079.7399
    unit: J
    printed: 132820 ft-lb
    source: BRACH1987
    at: Table 1
  experimental_energy_loss:
    value: 96519.3239
    unit: J
    printed: 71189 ft-lb
    source: BRACH1987
    at: Table 1
vossou2018_pim_errors:
  what: errors (PIM minus measured) of the separation velocities of Vossou & Koulocheris' least-squares PIM reconstruction with the
    initial velocities known (their FC1)
  v1:
    value:
    - 1.07
    - -0.22
    - 0.13
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
  v2:
    value:
    - 1.2
    - 0.39
    - 0.9
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
study_b:
  source: BOGDANOVIC
  at: Table 1
  v1:
    collision_velocity_test:
      value: 9.277778
      unit: m/s
      printed: 33.4 km/h
    collision_velocity_vc:
      value: 8.055556
      unit: m/s
      printed: 29.0 km/h
    post_collision_velocity_test:
      value: 5.277778
      unit: m/s
      printed: 19.0 km/h
    post_collision_velocity_vc:
      value: 3.694444
      unit: m/s
      printed: 13.3 km/h
    delta_v_test:
      value: 6.833333
      unit: m/s
      printed: 24.6 km/h
    delta_v_vc:
      value: 5.722222
      unit: m/s
      printed: 20.6 km/h
  v2:
    collision_velocity_test:
      value: 9.277778
      unit: m/s
      printed: 33.4 km/h
    collision_velocity_vc:
      value: 8.055556
      unit: m/s
      printed: 29.0 km/h
    post_collision_velocity_test:
      value: 7.027778
      unit: m/s
      printed: 25.3 km/h
    post_collision_velocity_vc:
      value: 7.444444
      unit: m/s
      printed: 26.8 km/h
    delta_v_test:
      value: 4.777778
      unit: m/s
      printed: 17.2 km/h
    delta_v_vc:
      value: 5.444444
      unit: m/s
      printed: 19.6 km/h
  restitution_kr: 0.25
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
  VOSSOU2018: Vossou, C.G., Koulocheris, D.V. (2018) 'A computational model for the reconstruction of vehicle collisions', Mobility
    & Vehicle Mechanics 44(3):27-42, doi:10.24874/mvm.2018.44.03.03.
notes:
- 'Vossou: ''Test no. 8 ... involved two intermediate vehicles'' (Chevelle/Torino class; App. D masses 2031 / 2136 kg). Neades: both
  vehicles 9.2 m/s at impact; CMs moved off along a common direction ~40-50 deg to V1''s original direction.'
