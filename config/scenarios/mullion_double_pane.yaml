name: mullion_double_pane
description: >
  Issue 9 family (not tuned on): two 0.74 m panes side by side, their frames meeting in a 6 cm
  mullion; the camera flies sideways at 1.5 m from the left pane's middle to the right one's. The
  speckle moves from one pane to the other and is gone while the mirror point is on the mullion;
  the pane without a speckle cannot be confirmed (expected: recall about half).
seed: 951
frames: 24
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [-0.45, 0, 1.5]}
    - {t: 2.3, position: [0.45, 0, 1.5]}
objects:
  - {type: pane, name: left pane, centre: [-0.40, 0, 3.0], size: [0.74, 1.0], frame: 0.03}
  - {type: pane, name: right pane, centre: [0.40, 0, 3.0], size: [0.74, 1.0], frame: 0.03}
  - {type: rectangle, name: back wall, centre: [0, 0, 5.0], size: [8, 3]}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
