name: open_space_yaw8_pitch4
description: >
  Issue 9 family (not tuned on): the issue's failing case, a framed pane yawed 8 deg and pitched
  4 deg in open space (nothing else within range), approached from 2.5 m to 0.7 m: the frame's far
  edge lies deeper than the speckle.
seed: 932
frames: 20
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.5]}
    - {t: 1.9, position: [0, 0, 2.3]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 3.0], size: [1.2, 1.0], yaw_deg: 8, pitch_deg: 4, frame: 0.06}
