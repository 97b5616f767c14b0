# Intersection crash with an EDR record of the eastbound car (SYNTHETIC record: written by
# make_records.py from this case's own simulation with known speeds, 1 km/h resolution and
# noise; see docs/edr.md). The eastbound car drives at 50 km/h without braking and strikes
# the northbound car crossing at 30 km/h. Rest evidence is wide (3 m, 20 deg): the EDR speed
# pins the approach speed, the rests do not.
#
#   crashrecon edr check examples/edr/intersection-eastbound.csv -o edr.png
#   crashrecon avoidance examples/edr/intersection-edr.yaml     # the avoidance section below
schema: crashrecon/1
name: Intersection, EDR of the eastbound car (synthetic)
vehicles:
  - model: generic-intermediate
    name: Eastbound
    initial: {x: -14 m, y: 0 m, heading: 0 deg, speed: 50 km/h}
    inputs:
      brake: {at: [0.9 s, 1.1 s], value: [0, 1]}
  - model: generic-compact
    name: Northbound
    initial: {x: 0 m, y: -8 m, heading: 90 deg, speed: 30 km/h}
    inputs:
      brake: {at: [1.0 s, 1.2 s], value: [0, 1]}
road:
  mu: 0.8
contact: {enabled: true, penetration_time: 50 ms, restitution: 0.1, friction: 0.5}
simulation: {t_max: 12 s}
evidence:
  rest:
    # SYNTHETIC like the record: this case's simulated rests rounded to 0.5 m and 5 deg, given
    # wide tolerances (3 m, 20 deg) as if the rests were poorly documented
    - {label: Eastbound rest (synthetic), vehicle: Eastbound, position: [1.5 m, 2 m], heading: 70 deg,
       tolerance: {position: 3 m, heading: 20 deg}}
    - {label: Northbound rest (synthetic), vehicle: Northbound, position: [6 m, 2.5 m], heading: 25 deg,
       tolerance: {position: 3 m, heading: 20 deg}}
edr:
  # the record as evidence: its pre-crash speeds (1 km/h) at their times relative to the
  # trigger, the trigger aligned with the first simulated impulse within the record's stated
  # time uncertainty (docs/edr.md)
  - {vehicle: Eastbound, file: intersection-eastbound.csv, use: [speed], before_start: initial_speed}
avoidance:
  # could the eastbound driver have stopped after seeing the northbound car cross the
  # sight line 6 m south of the crossing? (crashrecon avoidance CASE; docs/avoidance.md)
  vehicle: Eastbound
  hazard: {sight_line: [[-6 m, -6 m], [6 m, -6 m]], crossed_by: Northbound}
  speed_limit: 40 km/h
  friction: [0.7, 0.8]
free:
  - {path: "vehicles[0].initial.speed", bounds: [30 km/h, 70 km/h]}
  - {path: "vehicles[1].initial.speed", bounds: [10 km/h, 50 km/h]}
