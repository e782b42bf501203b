name: object_behind_pane
description: >
  Issue 9 family (expected hard; the paper's Glass Perimeter weakness): boxes 3 cm (behind the
  speckle) and 8 cm (to the right) behind a framed pane, closer than the sonar filter's 0.1 m
  margin, so they survive the filter and fill the space around the speckle. Head-on approach from
  2.5 m to 0.7 m.
seed: 971
frames: 20
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.5]}
    - {t: 1.9, position: [0, 0, 2.3]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 3.0], size: [1.2, 1.0], frame: 0.06}
  - {type: box, name: box 3 cm behind, centre: [-0.1, 0.15, 3.18], size: [0.45, 0.5, 0.3]}
  - {type: box, name: box 8 cm behind, centre: [0.4, 0.0, 3.23], size: [0.25, 0.6, 0.3]}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
