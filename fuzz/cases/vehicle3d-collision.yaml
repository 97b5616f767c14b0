schema: crashrecon/1
name: Fuzz base - two 3D cars (one on TMeasy tires) collide on a height grid with a ramp
description: >
  Reaches the 3D model's paths no bundled example reaches: two 3D vehicles in automatic
  contact (impulses carried to the bodies), TMeasy wheel spin on the 3D corners, anti-roll
  bars, roll centres and a YAML terrain grid with a ramp and a drop.
vehicles:
  - name: striking
    mass: 1500 kg
    cg_to_front_axle: 1.2 m
    wheelbase: 2.7 m
    track_front: 1.5 m
    track_rear: 1.5 m
    cg_height: 0.6 m
    length: 4.5 m
    width: 1.8 m
    front_overhang: 0.9 m
    dynamics: 3d
    tires:
      - model: tmeasy
        tmeasy:
          nominal_load: 4000 N
          long: {slope: [120000 N, 200000 N], peak_force: [3800 N, 7000 N], peak_slip: [0.12, 0.15], sliding_force: [3300 N, 6200 N], sliding_slip: [0.9, 0.95]}
          lat: {slope: [60000 N, 100000 N], peak_force: [3600 N, 6600 N], peak_slip: [0.3, 0.35], sliding_force: [3300 N, 6100 N], sliding_slip: [0.8, 0.9]}
          rolling_radius: 0.31 m
          spin_inertia: 1.2 kg m^2
    body3d:
      front: {anti_roll_rate: 15 kN/m, roll_centre_height: 8 cm}
    initial: {x: -8 m, y: 0 m, heading: 0 deg, speed: 50 km/h}
    inputs:
      brake: {at: [0 s, 0.4 s], value: [0, 1]}
      steer: {at: [0 s, 1 s], value: [0 deg, 4 deg]}
  - name: struck
    mass: 1300 kg
    cg_to_front_axle: 1.1 m
    wheelbase: 2.6 m
    track_front: 1.45 m
    track_rear: 1.45 m
    cg_height: 0.55 m
    length: 4.3 m
    width: 1.75 m
    front_overhang: 0.85 m
    dynamics: 3d
    initial: {x: 0 m, y: -1 m, heading: 90 deg, speed: 20 km/h}
terrain:
  grid:
    origin: [-20 m, -20 m]
    spacing: [5 m, 5 m]
    heights:
      - [0, 0, 0, 0, 0, 0, 0, 0, 0]
      - [0, 0, 0, 0, 0, 0, 0, 0, 0]
      - [0, 0, 0, 0, 0, 0, 0.4, 0, -1]
      - [0, 0, 0, 0, 0, 0, 0.4, 0, -1]
      - [0, 0, 0, 0, 0, 0, 0.4, 0, -1]
      - [0, 0, 0, 0, 0, 0, 0, 0, 0]
      - [0, 0, 0, 0, 0, 0, 0, 0, 0]
      - [0, 0, 0, 0, 0, 0, 0, 0, 0]
      - [0, 0, 0, 0, 0, 0, 0, 0, 0]
simulation:
  t_max: 8 s
