name: close_head_on_physical
description: >
  Issue 25 (physical sensor model, nothing tuned on): a head-on approach to a framed pane from 4.0 m
  to 0.3 m, five frames per 0.5 m bin, a floor and nothing behind the pane within range. The
  speckle's size, saturated core and halo come out of the sensor model (docs/simulator.md, "The
  physical sensor model"), not from a radius law; the suite sweeps the model's parameters on it.
seed: 2501
frames: 38
rate_hz: 10
sensor: {model: physical}
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.3]}
    - {t: 3.7, position: [0, 0, 4.0]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 4.3], size: [1.2, 1.0], frame: 0.06}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 12], pitch_deg: 90}
