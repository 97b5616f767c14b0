schema: crashrecon-validation-ricsac/1
test: 5
title: 'RICSAC 5: 10 deg front to rear, vehicle 1 (unnamed intermediate car) / vehicle 2 (unnamed mini car)'
configuration:
  group: front_to_rear_10
  printed: 10 deg front to rear
  source: NEADES2011
  at: Table 5.6
vehicles:
  v1:
    name: vehicle 1 (unnamed intermediate car)
    model: ricsac-torino-1974
    model_note: 'not named in any available source; App. D intermediate class (a Chevelle or a Torino): the Torino record''s wheelbase,
      CG position, track and CG height are used as estimates'
    mass:
      value: 2086.0
      unit: kg
      printed: 2086 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 5031.0
      unit: kg m^2
      printed: 5031 kg m^2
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
        value: 0.85
        unit: m
        printed: 85 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: 0.52
        unit: m
        printed: 52 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.04
        - 0.04
        - 0.05
        - 0.05
        - 0.06
        - 0.07
        unit: m
        printed: 4, 4, 5, 5, 6, 7 cm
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
        value: 7.06
        unit: m/s
        printed: 7.06 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 7.24
        unit: m/s
        printed: 7.24 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 7.29
        unit: m/s
        printed: 7.29 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
    impact_speed_sources:
      neades2011_measured:
        value: 17.7
        unit: m/s
        printed: 17.7 m/s
        source: NEADES2011
        at: Table 7.1 'Measured pre-impact speed' (also Table 7.2)
      vossou2018_magnitude:
        value: 17.75
        unit: m/s
        printed: 17.75 m/s
        source: VOSSOU2018
        at: computed from the cited table as |(Vix, Viy)| from Table 1
    impact_speed:
      value: 17.75
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources'
  v2:
    name: vehicle 2 (unnamed mini car)
    model: ricsac-civic-cvcc
    model_note: 'not named in any available source; App. D ''mini'' class: the Civic record (the series'' only mini car) is used for
      the estimated geometry'
    mass:
      value: 1147.0
      unit: kg
      printed: 1147 kg
      source: NEADES2011
      at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
    yaw_inertia:
      value: 1484.0
      unit: kg m^2
      printed: 1484 kg m^2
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
      face: rear
      face_note: vehicle 1's front strikes the rear of the stationary vehicle 2 (NEADES2011 Table 5.6)
      length_L:
        value: 1.35
        unit: m
        printed: 135 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      offset_D:
        value: -0.04
        unit: m
        printed: -4 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      crush:
        value:
        - 0.91
        - 0.93
        - 0.8
        - 0.58
        - 0.34
        - 0.15
        unit: m
        printed: 91, 93, 80, 58, 34, 15 cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
      stiffness_A:
        value: 64100.0
        unit: N/m
        printed: 641 N/cm
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
      stiffness_B:
        value: 260000.0
        unit: N/m^2
        printed: 26 N/cm^2
        source: NEADES2011
        at: Appendix D (raw RICSAC test data, from Jones & Baum via EDCRASH sample)
        note: CRASH3 crush stiffness of the EDCRASH sample data (App. D); the same values recur for the vehicles of one size class, so a category value, not measured for this vehicle
    delta_v:
      brach_smith_2002:
        value: 11.13
        unit: m/s
        printed: 11.13 m/s
        source: NEADES2011
        at: Table 5.3 / 5.4 'Brach & Smith [12]'
      mchenry_1997:
        value: 11.4
        unit: m/s
        printed: 11.4 m/s
        source: NEADES2011
        at: Table 5.3 'McHenry & McHenry [69]' (RICSAC-97)
      vossou_2018:
        value: 11.35
        unit: m/s
        printed: 11.35 m/s
        source: VOSSOU2018
        at: Table 7 'Absolute measured dV'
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
    impact_speed:
      value: 0.0
      unit: m/s
      chosen: vossou2018_magnitude
      why: '|initial velocity| of VOSSOU2018 Table 1, the velocity vectors the impulse-level tables use; the other printed values are
        listed under impact_speed_sources'
measured_velocities:
  frame: vossou2018
  v1:
    initial:
      value:
      - -17.75
      - 0.0
      - 0.0
      unit: m/s, m/s, rad/s
      printed: -17.75, 0.0 m/s, 0.0 rad/s
      source: VOSSOU2018
      at: Table 1
    separation:
      value:
      - -10.46
      - 0.17
      - -0.21
      unit: m/s, m/s, rad/s
      printed: -10.46, 0.17 m/s, -0.21 rad/s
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
      - -11.32
      - 0.84
      - -1.22
      unit: m/s, m/s, rad/s
      printed: -11.32, 0.84 m/s, -1.22 rad/s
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
    value: 0.053
    unit: '1'
    printed: '0.053'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
    ocr: OCR '053'
  impulse_ratio_mu:
    value: -0.09
    unit: '1'
    printed: '-0.09'
    source: BRACH1987
    at: Table 1 (e, mu from Brach 1983 SAE 830468 least-squares fit)
  initial_system_energy:
    value: 328704.5034
    unit: J
    printed: 242440 ft-lb
    source: BRACH1987
    at: Table 1
  experimental_energy_loss:
    value: 139368.5944
    unit: J
    printed: 102793 ft-lb
    source: BRACH1987
    at: Table 1
vossou2018_pim_errors:
  what: errors (PIM minus measured) of the separation velocities of Vossou & Koulocheris' least-squares PIM reconstruction with the
    initial velocities known (their FC1)
  v1:
    value:
    - 1.13
    - 0.92
    - 1.01
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
  v2:
    value:
    - -0.12
    - 1.13
    - 0.0
    unit: m/s, m/s, rad/s
    source: VOSSOU2018
    at: Table 4
use:
  statistics: true
  why: no known data conflict that invalidates the test
sources:
  BRACH1987: 'Brach, R.M. (1987) ''Energy Loss in Vehicle Collisions'', SAE 871993 (Table 1: e and mu from the least-squares fit of
    Brach 1983, SAE 830468).'
  NEADES2011: Neades, J.G.J. (2011) 'Developments in Road Vehicle Crush Analysis for Forensic Collision Investigation', PhD thesis,
    De Montfort University. Appendix D reproduces the RICSAC data of Jones & Baum (1978) as shipped with EDCRASH.
  VOSSOU2018: Vossou, C.G., Koulocheris, D.V. (2018) 'A computational model for the reconstruction of vehicle collisions', Mobility
    & Vehicle Mechanics 44(3):27-42, doi:10.24874/mvm.2018.44.03.03.
notes:
- 'Vehicles not named in any available source. Neades App. D: v1 intermediate class (2086 kg), v2 ''mini'' class rear (1147 kg). Target
  stationary.'
