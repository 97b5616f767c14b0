schema: crashrecon-validation-ricsac/1
test: 7
title: 'RICSAC 7: 60 deg front to side, Chevrolet Chevelle / Volkswagen Rabbit'
configuration:
  group: front_to_side_60
  printed: 60 deg front to side
  source: NEADES2011
  at: Table 5.6
vehicles:
  v1:
    name: Chevrolet Chevelle
    model: ricsac-chevelle-1974
    model_note: named Chevelle by SCURLOCK (vehicle 1 of RICSAC 7); App. D row unnamed
    mass:
      value: 1678.0
      unit: kg
      printed: 1678 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 4047.0
      unit: kg m^2
      printed: 4047 kg m^2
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
        value: 1.68
        unit: m
        printed: 168 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.1
        unit: m
        printed: 10 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.0
        - 0.03
        - 0.05
        - 0.1
        - 0.13
        - 0.16
        unit: m
        printed: 0, 3, 5, 10, 13, 16 cm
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
        value: 5.36
        unit: m/s
        printed: 5.36 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 5.36
        unit: m/s
        printed: 5.36 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 5.47
        unit: m/s
        printed: 5.47 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
    impact_speed_sources:
      neades2011_measured:
        value: 13.0
        unit: m/s
        printed: 13.0 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 13.01
        unit: m/s
        printed: 13.01 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
    impact_speed:
      value: 13.01
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources'
  v2:
    name: Volkswagen Rabbit
    model: ricsac-rabbit-1975
    model_note: named Rabbit by SCURLOCK (vehicle 2 of RICSAC 7); App. D row unnamed
    mass:
      value: 771.0
      unit: kg
      printed: 771 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 1467.0
      unit: kg m^2
      printed: 1467 kg m^2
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
        value: 2.76
        unit: m
        printed: 276 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: -0.22
        unit: m
        printed: -22 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.0
        - 0.28
        - 0.45
        - 0.53
        - 0.54
        - 0.2
        unit: m
        printed: 0, 28, 45, 53, 54, 20 cm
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
    delta_v:
      brach_smith_2002:
        value: 8.81
        unit: m/s
        printed: 8.81 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 8.85
        unit: m/s
        printed: 8.85 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 9.11
        unit: m/s
        printed: 9.11 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
    impact_speed_sources:
      neades2011_measured:
        value: 13.0
        unit: m/s
        printed: 13.0 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 13.01
        unit: m/s
        printed: 13.01 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
    impact_speed:
      value: 13.01
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources'
measured_velocities:
  frame: vossou2018
  v1:
    initial:
      value:
      - -13.01
      - 0.0
      - 0.0
      unit: m/s, m/s, rad/s
      printed: -13.01, 0.0 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -7.74
      - 1.48
      - -0.52
      unit: m/s, m/s, rad/s
      printed: -7.74, 1.48 m/s, -0.52 rad/s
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
      - 6.5
      - 11.27
      - 0.0
      unit: m/s, m/s, rad/s
      printed: 6.5, 11.27 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -2.22
      - 8.64
      - -3.35
      unit: m/s, m/s, rad/s
      printed: -2.22, 8.64 m/s, -3.35 rad/s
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
    value: 0.772
    unit: '1'
    printed: '0.772'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '~772'
  initial_system_energy:
    value: 242121.9692
    unit: J
    printed: 178580 ft-lb
    source: BRACH1987
    at: Table 1
  experimental_energy_loss:
    value: 133895.1573
    unit: J
    printed: 98756 ft-lb
    source: BRACH1987
    at: Table 1
vossou2018_pim_errors:
  what: errors (PIM minus measured) of the separation velocities of Vossou & Koulocheris' least-squares PIM reconstruction with the
    initial velocities known (their FC1)
  v1:
    value:
    - -1.18
    - -0.85
    - 2.17
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
  v2:
    value:
    - 0.38
    - 1.75
    - -0.66
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
virtual_crash_study_a:
  source: SCURLOCK
  colm_speed_pct_diff:
    v1: 5.645
    v2: -7.534
    at: Table 1 (COLM %-difference from the true initial speed)
  restitution: 0.212
  friction: 0.68
  coefficients_at: Table 2
  table3:
    v1:
      rest_displacement_pct: 0.359
      yaw_error_pct_of_360: 0.735
      initial_speed_pct_diff: -4.031
      delta_v_pct_diff: 14.63
      pdof_diff_pct_of_360: -2.18
    v2:
      rest_displacement_pct: 1.431
      yaw_error_pct_of_360: 1.946
      initial_speed_pct_diff: -4.746
      delta_v_pct_diff: 12.475
      pdof_diff_pct_of_360: -1.687
  table3_at: Table 3
use:
  statistics: false
  why: App. D masses 1678 / 771 kg are inconsistent with BRACH1987's initial system energy (242 kJ at 13.0 m/s implies about 2860 kg
    in total, not 2449 kg); shown, but left out of the summary statistics
sources:
  BRACH1987: 'Brach, R.M. (1987) ''Energy Loss in Vehicle Collisions'', SAE 871993 (Table 1: e and mu from the least-squares fit of
    Brach 1983, SAE 830468).'
  NEADES2011: Neades, J.G.J. (2011) 'Developments in Road Vehicle Crush Analysis for Forensic Collision Investigation', PhD thesis,
    De Montfort University. Appendix D reproduces the RICSAC data of Jones & Baum (1978) as shipped with EDCRASH.
  SCURLOCK: Scurlock, B. 'Reconstruction of 60 deg Front-to-Side Staged Collisions with the Virtual CRASH Software Application' (Virtual
    CRASH on RICSAC 1, 2, 6, 7).
  VOSSOU2018: Vossou, C.G., Koulocheris, D.V. (2018) 'A computational model for the reconstruction of vehicle collisions', Mobility
    & Vehicle Mechanics 44(3):27-42, doi:10.24874/mvm.2018.44.03.03.
notes:
- 'Vehicles not named in any available source (60 deg front-to-side group). Neades App. D masses 1678 / 771 kg look inconsistent: with
  the 13.0 m/s test speed they give 207 kJ, but Brach 1987 lists initial system energy 178,580 ft-lb (242 kJ) -> implied total mass
  ~2860 kg. Do not trust test-7 masses/inertias without the primary report.'
- SCURLOCK covers this test.
