name: mirror_no_glass
description: >
  Issue 9 family (not tuned on): no glass at all, a mirror (0.5 m square, reflectance 0.9) hung on
  an opaque wall, yawed 10 deg; approach from 2.6 m to 0.9 m. Its spot is a bright blob at the
  mirror's depth in a patch of no return: every frame with predicted glass is a false positive.
seed: 982
frames: 20
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.4]}
    - {t: 1.9, position: [0, 0, 2.1]}
objects:
  - {type: rectangle, name: wall, centre: [0, -0.2, 3.06], size: [6, 2.6]}
  - {type: rectangle, name: mirror, material: mirror, reflectance: 0.9, centre: [0.35, 0, 3.0], size: [0.5, 0.5], yaw_deg: 10}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
