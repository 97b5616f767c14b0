# The striking car of braking-abs-edr.yaml, driven by its own EDR record (SYNTHETIC:
# braking-abs-striking.csv) instead of drawn brake inputs: `follow_speed` makes the car
# follow the recorded pre-crash speeds (docs/edr.md, "A driver that follows the record"),
# from the record's first sample, 5 s before its trigger, to the impact; after the impulse
# the car brakes by its `brake` sequence. The driver follows the record as recorded, error
# sources included: the car strikes at 35.0 km/h, the record's last speed, against 30.0 km/h
# in braking-abs-edr.yaml, because the recorder samples up to 0.5 s before its stated times
# (the last sample was taken before the trigger, and the car braked on after it), and the
# record reads about 8 % low while ABS is active (synthetic wheel slip, stated in its
# header). Correct the record, or fit `trigger_at` to the other evidence, before relying on
# the path.
#
#   crashrecon simulate examples/edr/follow-edr.yaml -o out/follow-edr
schema: crashrecon/1
name: Car driven by its EDR speeds into a stopped car (synthetic record)
vehicles:
  - model: generic-intermediate
    name: Striking
    # 99.66 m before its position at the impulse of braking-abs-edr.yaml: the distance
    # the recorded speeds cover in the 5 s before the trigger
    initial: {x: -103.87 m, y: 0 m, heading: 0 deg, speed: 80 km/h}
    inputs:
      follow_speed: {edr: 0, trigger_at: 5 s}
      # after the impulse (the record's brake switch is on at the trigger): full ABS braking
      brake: 1
      abs: true
  - model: generic-compact
    name: Stopped
    initial: {x: 0 m, y: 0.3 m, heading: 0 deg, speed: 0 km/h}
road:
  mu: 0.8
contact: {enabled: true, penetration_time: 50 ms, restitution: 0.1, friction: 0.5}
simulation: {t_max: 12 s}
edr:
  - {label: ACM record of the striking car (synthetic), vehicle: Striking, file: braking-abs-striking.csv,
     use: [speed], before_start: initial_speed}
