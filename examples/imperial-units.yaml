# The braking-and-steering manoeuvre of examples/single-vehicle-brake-steer.yaml written in
# US customary units (lb, ft, in, mph, lb ft^2). Both files describe the same physics and
# compile to the same engine input (checked by tests/python/test_case_examples.py).
# The evidence is illustrative, not a measurement: the simulation's own rest pose and right
# front wheel path, rounded as a survey would record them.
schema: crashrecon/1
name: Single vehicle, braking and steering (imperial units)
vehicles:
  - name: Sedan
    mass: 3300 lb
    yaw_inertia: 58000 lb ft^2
    cg_to_front_axle: 3.5 ft
    wheelbase: 8.75 ft
    track_front: 5 ft
    track_rear: 4.9 ft
    cg_height: 21 in
    length: 15 ft
    width: 70 in
    front_overhang: 3 ft
    alpha_max: 9 deg
    initial:
      x: 0 ft
      y: 0 ft
      heading: 0 deg
      speed: 40 mph
    inputs:
      over: time
      steer: {at: [0.8 s, 1.3 s], value: [0 deg, 1.5 deg]}
      brake: {at: [0.8 s, 1.0 s], value: [0, 0.8]}
      abs: false

road:
  mu: 0.75
  grade: {slope: 2 %, downhill_direction: 0 deg}

simulation:
  dt: 2 ms
  t_max: 10 s

evidence:
  rest:
    - label: rest position (illustrative)
      vehicle: Sedan
      position: [143.8 ft, 6 ft]
      heading: 11 deg
      tolerance: {position: 6 ft, heading: 8 deg}
  tire_marks:
    - label: right front skid mark (illustrative)
      vehicle: Sedan
      wheel: fr
      points: [[60 ft, -2.5 ft], [90 ft, -2 ft], [120 ft, -0.25 ft]]
      tolerance: 2 ft
  speeds:
    - label: EDR pre-crash speed at 0 s (illustrative)
      vehicle: Sedan
      time: 0 s
      speed: 40 mph
      tolerance: 2 mph

free:
  - path: vehicles[0].initial.speed
    bounds: [30 mph, 50 mph]
  - path: road.mu
    bounds: [0.6, 0.9]
