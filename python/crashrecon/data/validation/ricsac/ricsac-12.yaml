schema: crashrecon-validation-ricsac/1
test: 12
title: 'RICSAC 12: 10 deg front to front, vehicle 1 (unnamed subcompact car) / vehicle 2 (unnamed intermediate car)'
configuration:
  group: front_to_front_10
  printed: 10 deg front to front
  source: NEADES2011
  at: Table 5.6
vehicles:
  v1:
    name: vehicle 1 (unnamed subcompact car)
    model: ricsac-pinto-1974
    model_note: 'not named; App. D subcompact class: the Pinto record is used for the estimated geometry'
    mass:
      value: 1420.0
      unit: kg
      printed: 1420 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 2700.0
      unit: kg m^2
      printed: 2700 kg m^2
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
      face: front
      face_note: front-to-front oblique (NEADES2011 Table 5.6)
      length_L:
        value: 0.81
        unit: m
        printed: 81 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.07
        unit: m
        printed: 7 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.98
        - 0.88
        - 0.75
        - 0.66
        - 0.5
        - 0.36
        unit: m
        printed: 98, 88, 75, 66, 50, 36 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      stiffness_A:
        value: 45400.0
        unit: N/m
        printed: 454 N/cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
      stiffness_B:
        value: 300000.0
        unit: N/m^2
        printed: 30 N/cm^2
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
    delta_v:
      brach_smith_2002:
        value: 18.77
        unit: m/s
        printed: 18.77 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 18.24
        unit: m/s
        printed: 18.24 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 18.75
        unit: m/s
        printed: 18.75 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
    impact_speed_sources:
      neades2011_measured:
        value: 13.6
        unit: m/s
        printed: 13.6 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 15.406
        unit: m/s
        printed: 15.406 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      bogdanovic_table1:
        value: 14.083333
        unit: m/s
        printed: 50.7 km/h
        source: BOGDANOVIC
        at: Table 1 (test collision velocity)
    impact_speed:
      value: 14.083333
      unit: m/s
      chosen: bogdanovic_table1
      why: 'conflict: NEADES2011 13.6 / 14.0 m/s; VOSSOU2018 Table 1 gives |Vi1| = 15.41 m/s and |Vi2| = 14.08 m/s; BRACH1987''s initial
        system energy (343.4 kJ) with the App. D masses implies 14.08 m/s for both if equal; BOGDANOVIC Table 1 prints 50.7 km/h (14.08
        m/s) for both, so 14.08 m/s is used for both'
  v2:
    name: vehicle 2 (unnamed intermediate car)
    model: ricsac-torino-1974
    model_note: 'not named; App. D intermediate class: the Torino record is used for the estimated geometry'
    mass:
      value: 2046.0
      unit: kg
      printed: 2046 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 4935.0
      unit: kg m^2
      printed: 4935 kg m^2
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
      face_note: front-to-front oblique (NEADES2011 Table 5.6)
      length_L:
        value: 0.72
        unit: m
        printed: 72 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: -0.27
        unit: m
        printed: -27 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 1.0
        - 0.84
        - 0.73
        - 0.6
        - 0.49
        - 0.38
        unit: m
        printed: 100, 84, 73, 60, 49, 38 cm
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
        value: 11.26
        unit: m/s
        printed: 11.26 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 11.93
        unit: m/s
        printed: 11.93 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 13.1
        unit: m/s
        printed: 13.1 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
    impact_speed_sources:
      neades2011_measured:
        value: 14.0
        unit: m/s
        printed: 14.0 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 14.083
        unit: m/s
        printed: 14.083 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
      bogdanovic_table1:
        value: 14.083333
        unit: m/s
        printed: 50.7 km/h
        source: BOGDANOVIC
        at: Table 1 (test collision velocity)
    impact_speed:
      value: 14.083333
      unit: m/s
      chosen: bogdanovic_table1
      why: 'conflict: NEADES2011 13.6 / 14.0 m/s; VOSSOU2018 Table 1 gives |Vi1| = 15.41 m/s and |Vi2| = 14.08 m/s; BRACH1987''s initial
        system energy (343.4 kJ) with the App. D masses implies 14.08 m/s for both if equal; BOGDANOVIC Table 1 prints 50.7 km/h (14.08
        m/s) for both, so 14.08 m/s is used for both'
measured_velocities:
  frame: vossou2018
  v1:
    initial:
      value:
      - -14.8
      - -4.28
      - 0.0
      unit: m/s, m/s, rad/s
      printed: -14.8, -4.28 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - 4.28
      - -0.49
      - 1.57
      unit: m/s, m/s, rad/s
      printed: 4.28, -0.49 m/s, 1.57 rad/s
      source: VOSSOU2018
      at: Table 1
    axis_angle_theta:
      value: -10.0
      unit: deg
      printed: -10.0 deg
      source: VOSSOU2018
      at: Table 2
      note: angle of the vehicle axis to global x, modulo 180 deg
  v2:
    initial:
      value:
      - 13.87
      - 2.44
      - 0.0
      unit: m/s, m/s, rad/s
      printed: 13.87, 2.44 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - 1.93
      - -2.94
      - 1.05
      unit: m/s, m/s, rad/s
      printed: 1.93, -2.94 m/s, 1.05 rad/s
      source: VOSSOU2018
      at: Table 1
    axis_angle_theta:
      value: 0.0
      unit: deg
      printed: 0.0 deg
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
    value: 0.1
    unit: '1'
    printed: '0.1'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '-100' read as .100
  impulse_ratio_mu:
    value: 0.031
    unit: '1'
    printed: '0.031'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '.O31'
  initial_system_energy:
    value: 343428.6863
    unit: J
    printed: 253300 ft-lb
    source: BRACH1987
    at: Table 1
  experimental_energy_loss:
    value: 311519.5109
    unit: J
    printed: 229765 ft-lb
    source: BRACH1987
    at: Table 1
vossou2018_pim_errors:
  what: errors (PIM minus measured) of the separation velocities of Vossou & Koulocheris' least-squares PIM reconstruction with the
    initial velocities known (their FC1)
  v1:
    value:
    - -0.18
    - 0.99
    - -0.97
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
  v2:
    value:
    - -0.68
    - -2.44
    - 0.21
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
study_b:
  source: BOGDANOVIC
  at: Table 1
  v1:
    collision_velocity_test:
      value: 14.083333
      unit: m/s
      printed: 50.7 km/h
    collision_velocity_vc:
      value: 14.138889
      unit: m/s
      printed: 50.9 km/h
    post_collision_velocity_test:
      value: 3.888889
      unit: m/s
      printed: 14.0 km/h
    post_collision_velocity_vc:
      value: 4.138889
      unit: m/s
      printed: 14.9 km/h
    delta_v_test:
      value: 17.916667
      unit: m/s
      printed: 64.5 km/h
    delta_v_vc:
      value: 18.277778
      unit: m/s
      printed: 65.8 km/h
  v2:
    collision_velocity_test:
      value: 14.083333
      unit: m/s
      printed: 50.7 km/h
    collision_velocity_vc:
      value: 14.972222
      unit: m/s
      printed: 53.9 km/h
    post_collision_velocity_test:
      value: 3.25
      unit: m/s
      printed: 11.7 km/h
    post_collision_velocity_vc:
      value: 3.527778
      unit: m/s
      printed: 12.7 km/h
    delta_v_test:
      value: 11.805556
      unit: m/s
      printed: 42.5 km/h
    delta_v_vc:
      value: 12.694444
      unit: m/s
      printed: 45.7 km/h
  restitution_kr: 0.1
  friction: 0.46
  note: Kr and friction are the Virtual CRASH values ('no test data available')
use:
  statistics: false
  why: VOSSOU2018's vehicle-1 lateral initial velocity (-4.28 m/s) is inconsistent with BRACH1987's initial system energy and with the
    10 deg configuration; shown, but left out of the summary statistics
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
- 'Vehicles not named in any available source; App. D: v1 subcompact class 1420 kg, v2 intermediate 2046 kg.'
- 'Speed conflict: Neades 13.6 / 14.0 m/s; Vossou Vi1=(-14.8,-4.28) -> |Vi1|=15.41 m/s and |Vi2|=14.08 m/s. Brach 1987 energy (253,300
  ft-lb) with App. D masses implies V1 ~ V2 ~ 14.1 m/s, i.e. Vossou''s Vi1y looks wrong.'
