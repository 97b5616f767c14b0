schema: crashrecon/1
name: Run-off-road over a kerb and an embankment (3D vehicle model)
description: >
  A mid-size car at 80 km/h drifts to the right off a level road, strikes a 12 cm kerb,
  crosses the grass verge and goes down a 1.5 m embankment to the field below, braking
  from 1.2 s. The terrain is an ESRI ASCII grid (verge.asc, written by make_terrain.py).
  The 3D model (dynamics: 3d) gives roll, pitch, wheel lift and the landing; the
  suspension values not given are the engine's estimates (listed in the report).
  Illustrative: no real crash, no evidence.
vehicles:
  - name: car
    mass: 1450 kg
    yaw_inertia: 2350 kg m^2
    cg_to_front_axle: 1.15 m
    wheelbase: 2.70 m
    track_front: 1.55 m
    track_rear: 1.55 m
    cg_height: 0.55 m
    length: 4.60 m
    width: 1.80 m
    front_overhang: 0.90 m
    dynamics: 3d
    body3d:
      front: {anti_roll_rate: 20 kN/m, roll_centre_height: 5 cm}
      rear: {anti_roll_rate: 8 kN/m, roll_centre_height: 10 cm}
    initial: {x: 0 m, y: 0 m, heading: 0 deg, speed: 80 km/h}
    inputs:
      steer: {at: [0 s, 0.3 s, 0.8 s, 1.2 s], value: [0 deg, -2.5 deg, -2.5 deg, 0 deg]}
      brake: {at: [0 s, 1.5 s, 1.8 s], value: [0, 0, 0.8]}
road:
  mu: 0.8
terrain:
  file: verge.asc
contact:
  enabled: false
simulation:
  t_max: 12 s
