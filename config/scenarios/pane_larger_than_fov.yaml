name: pane_larger_than_fov
description: >
  Issue 9 family (expected hard): a 4 m x 1.8 m pane (floor to 1.8 m) fills the whole image from
  1.6 m to 0.6 m; no frame is in view, so nothing bounds the empty region but the image border.
  A wall 1.5 m behind the pane.
seed: 941
frames: 20
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.4]}
    - {t: 1.9, position: [0, 0, 1.4]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 2.0], size: [4.0, 1.8], frame: 0.06}
  - {type: rectangle, name: back wall, centre: [0, 0, 3.5], size: [8, 3]}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
