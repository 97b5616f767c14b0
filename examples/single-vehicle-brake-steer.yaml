# A single car brakes and steers left: 0.8 s reaction, then brake force builds up over
# 0.2 s to 80 % of the available friction while the driver steers 1.5 deg (road wheel)
# to the left, on a road that falls 2 % in the direction of travel.
#
# The vehicle is fully specified (no database record). Its values are the exact metric
# equivalents of examples/imperial-units.yaml (same case in imperial units; a test checks
# that both compile to the same engine input). The evidence is illustrative, not a
# measurement: the rest pose and the right front wheel's path are this simulation's own,
# rounded as a survey in feet would record them, so the case meets its evidence (a test
# checks that every bundled example does).
schema: crashrecon/1
name: Single vehicle, braking and steering
vehicles:
  - name: Sedan
    mass: 1496.854821 kg
    yaw_inertia: 2444.1263854406784 kg m^2
    cg_to_front_axle: 1.0668 m
    wheelbase: 2.667 m
    track_front: 1.524 m
    track_rear: 1.49352 m
    cg_height: 0.5334 m
    length: 4.572 m
    width: 1.778 m
    front_overhang: 0.9144 m
    alpha_max: 9 deg
    initial:
      x: 0 m
      y: 0 m
      heading: 0 deg
      speed: 64.37376 km/h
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
      position: [43.83024 m, 1.8288 m]
      heading: 11 deg
      tolerance: {position: 1.8288 m, heading: 8 deg}
  tire_marks:
    - label: right front skid mark (illustrative)
      vehicle: Sedan
      wheel: fr
      points: [[18.288 m, -0.762 m], [27.432 m, -0.6096 m], [36.576 m, -0.0762 m]]
      tolerance: 0.6096 m
  speeds:
    - label: EDR pre-crash speed at 0 s (illustrative)
      vehicle: Sedan
      time: 0 s
      speed: 64.37376 km/h
      tolerance: 3.218688 km/h

free:
  - path: vehicles[0].initial.speed
    bounds: [48.28032 km/h, 80.4672 km/h]
  - path: road.mu
    bounds: [0.6, 0.9]
