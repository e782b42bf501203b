name: head_on_clear
description: >
  Paper, Table "Speckle Detection and Empty Space Segmentation", row "Head-on (Clear)": a hand-carried
  quadrotor walks straight at a framed glass pane with nothing behind it.
seed: 11
frames: 60
rate_hz: 10
trajectory:
  jitter: {position_m: 0.005, yaw_deg: 0.3, pitch_deg: 0.3}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.0]}
    - {t: 6.0, position: [0, 0, 2.2]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 3.2], size: [1.2, 1.0], frame: 0.06}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
