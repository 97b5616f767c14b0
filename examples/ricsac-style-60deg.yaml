# RICSAC test 6: 60-degree front-to-side collision, 1974 Chevrolet Chevelle Malibu into the
# right side of a 1975 VW Rabbit (Calspan RICSAC staged collisions for NHTSA, 1978).
#
# Impact states and rest positions: Day, "Validation of the SIMON Model for Vehicle Handling
# and Collision Simulation", SAE 2004-01-1207, Fig. 11 (t = 0 is the contact onset) and
# Table 7 (experiment rows, VC-8). Day's frame is read as SAE-like (Y to the right, heading
# clockwise); it is mirrored here into crashrecon's ISO frame (y left, heading counter-
# clockwise): y = -Y_Day, heading = -psi_Day. Mirroring the whole scene changes no physics.
# Test masses and yaw inertias: RICSAC test 6 (Neades 2011, App. D).
#
# Restitution, inter-vehicle friction, contact plane, impulse point and the post-impact drag
# and steer of the damaged wheels are not measured: their values here are the fit of
# `crashrecon reconstruct examples/ricsac-style-60deg.yaml` to all the evidence below (seed
# 0, from Scurlock's Virtual CRASH values 0.09 / 0.65, the contact plane along the Rabbit's
# right side and the centre of the overlap as starts), rounded; the simulation as written
# meets every evidence item within its tolerance (a test checks it). The fitted impulse
# point lies near the Chevelle's centre line, about 0.75 m outside the Rabbit's undeformed
# outline: the planar impulse model puts it where the rest poses need it (the RICSAC
# validation's fit of test 6 also ends at its point bounds, docs/validation/ricsac.md 3a).
schema: crashrecon/1
name: RICSAC 6 (60 deg front-to-side)
description: >-
  Chevelle (V1) strikes the right side of the Rabbit (V2) at about 21.5 mph each; the
  simulation starts at the impact, as in Scurlock's Virtual CRASH reconstruction.

vehicles:
  - model: ricsac-chevelle-1974
    name: Chevelle
    mass: 1950 kg              # RICSAC test 6 test mass (the record holds test 1's)
    yaw_inertia: 4703 kg m^2   # RICSAC test 6, CRASH3 category value
    initial:
      x: 1.1 ft
      y: 0.02 ft
      heading: 0 deg
      speed: 21.51 mph         # Day Fig. 11 velocity panel at t = 0
    inputs:
      # the cars were released before impact (no braking or steering); the drag and the
      # steer of the damaged wheels after the impact are unknown: constants, fitted (free)
      brake: 0.087
      steer: -2.3 deg
  - model: ricsac-rabbit-1975
    name: Rabbit
    driven_axle: front
    initial:
      x: 12.2 ft
      y: -1.14 ft
      heading: -120.2 deg
      speed: 21.4 mph
    inputs:
      brake: 0.16              # post-impact drag and steer of the damaged wheels, fitted
      steer: 0.4 deg

impacts:
  - vehicle: Chevelle
    partner: {vehicle: Rabbit}
    time: 0 s
    point: [2.12 m, 0.08 m]      # fitted (start: the overlap centre, [2.7 m, -0.45 m])
    plane_angle: -125.1 deg      # fitted (start: along the Rabbit's right side, -120.2 deg)
    restitution: 0.0             # fitted (start 0.09)
    friction: 0.88               # fitted (start 0.65)

contact:
  enabled: false                 # the vehicles start in contact: only the explicit impulse

simulation:
  t_max: 15 s

evidence:
  rest:
    - label: Chevelle rest (Day 2004 Table 7)
      vehicle: Chevelle
      position: [60 ft, -11 ft]
      heading: -15 deg
      tolerance: {position: 1 m, heading: 5 deg}
    - label: Rabbit rest (Day 2004 Table 7)
      vehicle: Rabbit
      position: [20 ft, -21 ft]
      heading: -242 deg
      tolerance: {position: 1 m, heading: 5 deg}
  speeds:
    - label: Chevelle impact speed (test)
      vehicle: Chevelle
      impact: 0
      speed: 21.47 mph
      tolerance: 0.5 mph
    - label: Rabbit impact speed (test)
      vehicle: Rabbit
      impact: 0
      speed: 21.47 mph
      tolerance: 0.5 mph
  delta_v:
    - label: Chevelle delta-v (Brach & Smith corrected RICSAC value)
      vehicle: Chevelle
      impact: 0
      delta_v: 4.11 m/s
      tolerance: 1 m/s
    - label: Rabbit delta-v (Brach & Smith corrected RICSAC value)
      vehicle: Rabbit
      impact: 0
      delta_v: 6.53 m/s
      tolerance: 1 m/s

free:
  - path: vehicles[0].initial.speed
    bounds: [15 mph, 28 mph]
  - path: vehicles[1].initial.speed
    bounds: [15 mph, 28 mph]
  - path: impacts[0].restitution
    bounds: [0, 0.3]
  - path: impacts[0].friction
    bounds: [0.2, 1.0]
  - path: impacts[0].plane_angle
    bounds: [-135 deg, -105 deg]
  - path: vehicles[0].inputs.brake.value[0]
    bounds: [0, 1]
  - path: vehicles[1].inputs.brake.value[0]
    bounds: [0, 1]
  # the impulse point is uncertain within the overlap (Chevelle front right / Rabbit side)
  - path: impacts[0].point[0]
    bounds: [2.0 m, 3.4 m]
  - path: impacts[0].point[1]
    bounds: [-1.2 m, 0.3 m]
  - path: vehicles[0].inputs.steer.value[0]
    bounds: [-10 deg, 10 deg]
  - path: vehicles[1].inputs.steer.value[0]
    bounds: [-10 deg, 10 deg]
