# Brach's worked sideswipe (R.M. Brach, R.M. Brach & K.J. Pongetti, SAE 2014-01-0469,
# "Example reconstruction", Table 5 / Figure 14) written as a case: a full-size pickup and a
# crossover utility in a high-speed sideswipe, the crossover's EDR giving its pre-crash speed
# (68.0 mph) and longitudinal delta-V (32.5 km/h). Every number below is the paper's, in its
# units: masses and yaw inertias, the CG positions from the printed impulse-point distances d
# and angles phi, theta (the impulse point at the origin, the time of the impulse t = 0),
# the speeds, and Brach's fitted restitution e = 0.158, impulse ratio 70.8 % of its critical
# value and crush-plane angle Gamma = 82.348 deg (the plane's tangent lies at Gamma + 90 deg).
# The vehicles' footprints and tires are the database's generic pickup and SUV (the paper
# gives none; they act only after the impulse). Checked against the paper's printed outputs by
# tests/python/test_brach_worked_example.py (post-impact velocities, impulse, energy loss).
#
#   crashrecon simulate examples/edr/brach-sideswipe.yaml -o out/brach
#   crashrecon reconstruct examples/edr/brach-sideswipe.yaml -o out/brach-fit
#
# The reconstruction frees both speeds: the EDR's speed pins the crossover's and its Delta-V
# pins the pickup's (through the impulse), as in the paper.
schema: crashrecon/1
name: Brach et al. 2014 worked sideswipe (pickup and crossover, EDR of the crossover)
vehicles:
  - model: generic-pickup
    name: Pickup
    mass: 176.70 slug
    yaw_inertia: 4327.15 slug ft^2
    initial: {x: 6.1319 ft, y: 2.9393 ft, heading: 180 deg, speed: 59.79 ft/s}
  - model: generic-suv
    name: Crossover
    mass: 117.49 slug
    yaw_inertia: 2426.80 slug ft^2
    initial: {x: -5.4480 ft, y: -2.5139 ft, heading: 2.04 deg, course: 2.0399 deg, speed: 99.733 ft/s}
impacts:
  - {vehicle: Pickup, partner: {vehicle: Crossover}, time: 0 s, point: [0 ft, 0 ft], plane_angle: 172.348 deg,
     restitution: 0.158, impulse_ratio: 0.708}
contact: {enabled: false}
road: {mu: 0.7}
simulation: {t_max: 1 s}
edr:
  - {vehicle: Crossover, file: brach-crossover.csv, use: [speed, delta_v], delta_v_time: 250 ms,
     before_start: initial_speed, label: EDR of the crossover (Brach et al. 2014)}
free:
  - {path: "vehicles[0].initial.speed", bounds: [20 mph, 60 mph]}
  - {path: "vehicles[1].initial.speed", bounds: [40 mph, 90 mph]}
