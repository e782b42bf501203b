name: mirror_behind_glass
description: >
  Issue 9 family (not tuned on): a mirror (reflectance 0.9, 0.4 m square, yawed 12 deg) 0.6 m
  behind a framed pane, to the right. It shows the illuminator's spot too, about ten times brighter
  than the pane's speckle and 128 px to the right of it: a second bright blob that is not the
  speckle, at the mirror's depth. Head-on approach from 2.2 m to 0.6 m.
seed: 981
frames: 20
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.8]}
    - {t: 1.9, position: [0, 0, 2.4]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 3.0], size: [1.2, 1.0], frame: 0.06}
  - {type: rectangle, name: mirror, material: mirror, reflectance: 0.9, centre: [0.42, 0, 3.6], size: [0.4, 0.4], yaw_deg: 12}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
