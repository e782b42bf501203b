name: angled_5_background
description: >
  Paper, Table "Speckle Detection and Empty Space Segmentation", rows "Angled (Background)" and
  "(Bg w/o Sonar)": the 5 deg approach with clutter 0.4-1.0 m behind the pane.
seed: 14
frames: 60
rate_hz: 10
trajectory:
  jitter: {position_m: 0.005, yaw_deg: 0.3, pitch_deg: 0.3}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.0]}
    - {t: 6.0, position: [0, 0, 2.2]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 3.2], size: [1.2, 1.0], yaw_deg: 5, frame: 0.06}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
  - {type: box, name: box behind, centre: [-0.1, 0.1, 3.9], size: [0.4, 0.5, 0.3]}
  - {type: box, name: box left, centre: [-0.45, 0.3, 3.7], size: [0.3, 1.2, 0.3]}
  - {type: box, name: shelf right, centre: [0.45, -0.2, 4.1], size: [0.25, 0.8, 0.3]}
