name: sweep_head_on_exp100
description: >
  Issue 9 distance sweep (not tuned on): a head-on approach from 3.45 m to 0.55 m at 1 m/s, five
  frames per 0.5 m bin, clear (a floor, nothing behind the pane within the ToF's range). The speckle's
  radius law has exponent 1.0 (docs/simulator.md: R = 26 / d^1.0 px).
seed: 901
frames: 30
rate_hz: 10
speckle: {exponent: 1.0}
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.55]}
    - {t: 2.9, position: [0, 0, 3.45]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 4.0], size: [1.2, 1.0], frame: 0.06}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
