# 90-degree T-bone at an intersection, found by automatic contact detection: the vehicles
# start apart, drive into each other, and the impulse is exchanged a penetration time after
# their outlines first touch. Vehicles are generic class records of the database.
#
# The evidence below is illustrative (what a scene survey would provide), not a
# measurement of a real collision: the rest poses are this simulation's own, rounded, so the
# case meets its evidence (a test checks that every bundled example does); the tolerances
# are set wide, as for marks placed by eye. The automatic contact lets the undeformed outlines
# penetrate in place of crush (0.69 m when the impulse is exchanged, 50 ms after first touch);
# the cars stay engaged for 0.41 s after it, a sustained contact resolved every step (one
# contact record: its duration, impulse and work), and they come to rest 0.46 m apart.
schema: crashrecon/1
name: T-bone, 90 deg, automatic contact
description: >-
  An intermediate car (V1, eastbound, 50 km/h) strikes the left side of a compact car (V2,
  northbound, 30 km/h) that crosses its path. Both drivers brake hard after the impact.

vehicles:
  - model: generic-intermediate
    name: Eastbound
    initial: {x: -14 m, y: 0 m, heading: 0 deg, speed: 50 km/h}
    inputs:
      over: time
      brake: {at: [0.9 s, 1.1 s], value: [0, 1]}   # panic braking just after the impact
  - model: generic-compact
    name: Northbound
    initial: {x: 0 m, y: -8 m, heading: 90 deg, speed: 30 km/h}
    inputs:
      brake: {at: [1.0 s, 1.2 s], value: [0, 1]}

road:
  mu: 0.8

contact:
  enabled: true
  penetration_time: 50 ms
  restitution: 0.1
  friction: 0.5

simulation:
  t_max: 12 s

evidence:
  impact_points:
    - label: gouge and debris centre (illustrative)
      impact: 0
      position: [-0.7 m, -0.3 m]
      tolerance: 1.5 m
  rest:
    - label: Eastbound rest (illustrative)
      vehicle: Eastbound
      position: [1.7 m, 2.0 m]
      heading: 70 deg
      tolerance: {position: 3 m, heading: 20 deg}
    - label: Northbound rest (illustrative)
      vehicle: Northbound
      position: [5.9 m, 2.3 m]
      heading: 25 deg
      tolerance: {position: 3 m, heading: 20 deg}

free:
  - path: vehicles[0].initial.speed
    bounds: [30 km/h, 70 km/h]
    prior: {distribution: normal, mean: 50 km/h, sd: 8 km/h}
  - path: vehicles[1].initial.speed
    bounds: [10 km/h, 50 km/h]
  - path: contact.restitution
    bounds: [0, 0.3]
