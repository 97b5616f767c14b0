# A car brakes hard with ABS for about 1.9 s before striking a stationary car (SYNTHETIC record
# of the striking car: make_records.py, from this case's simulation). Under ABS braking the
# wheels slip, so the wheel-speed-based EDR speed reads LOW during braking (the record
# applies a synthetic 8 % slip during ABS activity, marked in its header), while the last
# pre-crash sample, taken up to 0.5 s before the trigger, still reads HIGHER than the speed
# at impact because the car kept braking after it. Both effects are what docs/edr.md lists
# as error sources; the issue's "over-reads under braking" is the second one (relative to
# the impact speed), not wheel slip, which makes the record read low.
#
#   crashrecon edr check examples/edr/braking-abs-striking.csv -o edr.png
#   crashrecon avoidance examples/edr/braking-abs-edr.yaml --hazard-distance "45 m" --speed-limit "50 km/h"
#   (the options as in the avoidance section below; an option given overrides the section)
schema: crashrecon/1
name: ABS braking into a stopped car, EDR of the striking car (synthetic)
vehicles:
  - model: generic-intermediate
    name: Striking
    initial: {x: -40 m, y: 0 m, heading: 0 deg, speed: 80 km/h}
    inputs:
      brake: {at: [0.3 s, 0.5 s], value: [0, 1]}
      abs: true
  - model: generic-compact
    name: Stopped
    initial: {x: 0 m, y: 0.3 m, heading: 0 deg, speed: 0 km/h}
road:
  mu: 0.8
contact: {enabled: true, penetration_time: 50 ms, restitution: 0.1, friction: 0.5}
simulation: {t_max: 12 s}
edr:
  # the record as evidence: speeds (one-sided while ABS braking: wheel slip reads low), the
  # brake-switch onset, and the crash-pulse delta-v at the end of its window (the peak of a
  # noisy pulse is biased high, docs/edr.md)
  - {vehicle: Striking, file: braking-abs-striking.csv, delta_v_time: 250 ms, before_start: initial_speed}
avoidance:
  vehicle: Striking
  hazard: {distance: 45 m}
  speed_limit: 50 km/h
