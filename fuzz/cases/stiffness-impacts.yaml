# A fuzz base case (fuzz/make_seeds.py writes its core spec to fuzz/seeds/): the crush
# stiffness impact model (impacts[].model: stiffness) against another car and against a
# wall, with friction, restitution and automatic contact after the impacts.
schema: crashrecon/1
name: fuzz base - crush stiffness impacts
vehicles:
  - model: generic-intermediate
    name: Car
    initial: {x: 0 m, y: 0 m, heading: 0 deg, speed: 40 km/h}
  - model: generic-compact
    name: Other
    initial: {x: 4.3 m, y: 0.5 m, heading: 90 deg, speed: 20 km/h}
obstacles:
  - name: wall
    polygon: [[12 m, -10 m], [13 m, -10 m], [13 m, 10 m], [12 m, 10 m]]
impacts:
  - vehicle: Car
    partner: {vehicle: Other}
    time: 0 s
    point: [2.1 m, 0.3 m]
    plane_angle: 90 deg
    restitution: 0.15
    friction: 0.6
    model: stiffness
    stiffness:
      width: 1.2 m
      faces: [{a: 624 N/cm, b: 23 N/cm^2}, {a: 350 N/cm, b: 10 N/cm^2}]
  - vehicle: Other
    partner: {obstacle: wall}
    time: 1.5 s
    point: [12 m, 0 m]
    plane_angle: 90 deg
    restitution: 0.1
    friction: 0.3
    model: stiffness
    stiffness:
      width: 0.8 m
      stations: 4
      substep: 0.2 ms
      faces: [{a: 400 N/cm, b: 15 N/cm^2}]
contact: {enabled: true}
simulation: {t_max: 6 s}
