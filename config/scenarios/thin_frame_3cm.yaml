name: thin_frame_3cm
description: >
  Issue 9 family (not tuned on): a pane in a 3 cm frame (2-8 px wide in the image) on a stand, a
  wall 1.2 m behind it; head-on approach from 2.5 m to 0.7 m. Around the frame the wall is seen
  directly, through the glass it is seen up to the glass transmission range.
seed: 923
frames: 20
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.5]}
    - {t: 1.9, position: [0, 0, 2.3]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 3.0], size: [1.2, 1.0], frame: 0.03}
  - {type: rectangle, name: back wall, centre: [0, 0, 4.2], size: [6, 3]}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
