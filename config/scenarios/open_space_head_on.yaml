name: open_space_head_on
description: >
  Issue 9 family (not tuned on): a framed pane in open space, nothing else within the ToF's range
  (no floor, no wall): around the frame the image is as empty as the glass. Head-on approach from
  2.5 m to 0.7 m.
seed: 931
frames: 20
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.5]}
    - {t: 1.9, position: [0, 0, 2.3]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 3.0], size: [1.2, 1.0], frame: 0.06}
