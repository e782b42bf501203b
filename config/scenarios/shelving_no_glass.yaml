name: shelving_no_glass
description: >
  No glass (a probe nobody here tuned for, helper-30, 2026-12-22): open-backed shelving with small
  items (8-20 cm) in front of a far wall beyond the ToF's range, approach 3.5 m -> 1.5 m, then a
  0.6 m slide. Expected to fail: the shelf boards' tops are past the ToF's grazing limit, so each
  item is a small flat return floating in empty space at the sonar's range, as a speckle is; the
  map then draws the false panes over the open air around the unit.
seed: 3106
frames: 60
rate_hz: 10
trajectory:
  jitter: {position_m: 0.01, yaw_deg: 0.5, pitch_deg: 0.5}
  keyframes:
    - {t: 0, position: [0, 0, -0.3]}
    - {t: 2.7, position: [0, 0, 1.6]}
    - {t: 5.9, position: [0.6, 0, 1.7], pitch_deg: -3}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.2, 4], size: [16, 20], pitch_deg: 90}
  - {type: rectangle, name: far wall, centre: [0, -0.5, 9], size: [16, 4]}
  - {type: box, name: upright -1.0 3.0, centre: [-1, 0.3, 3], size: [0.03, 1.8, 0.03]}
  - {type: box, name: upright -1.0 3.4, centre: [-1, 0.3, 3.4], size: [0.03, 1.8, 0.03]}
  - {type: box, name: upright 0.0 3.0, centre: [0, 0.3, 3], size: [0.03, 1.8, 0.03]}
  - {type: box, name: upright 0.0 3.4, centre: [0, 0.3, 3.4], size: [0.03, 1.8, 0.03]}
  - {type: box, name: upright 1.0 3.0, centre: [1, 0.3, 3], size: [0.03, 1.8, 0.03]}
  - {type: box, name: upright 1.0 3.4, centre: [1, 0.3, 3.4], size: [0.03, 1.8, 0.03]}
  - {type: box, name: shelf 0, centre: [0, 1, 3.2], size: [2.03, 0.02, 0.43]}
  - {type: box, name: shelf 1, centre: [0, 0.55, 3.2], size: [2.03, 0.02, 0.43]}
  - {type: box, name: shelf 2, centre: [0, 0.1, 3.2], size: [2.03, 0.02, 0.43]}
  - {type: box, name: shelf 3, centre: [0, -0.35, 3.2], size: [2.03, 0.02, 0.43]}
  - {type: box, name: item 0 -0.90, centre: [-0.84, 0.93, 3.179], size: [0.12, 0.12, 0.1]}
  - {type: box, name: item 0 -0.70, centre: [-0.66, 0.95, 3.1731], size: [0.08, 0.08, 0.1]}
  - {type: box, name: item 0 -0.54, centre: [-0.44, 0.93, 3.1075], size: [0.2, 0.12, 0.1]}
  - {type: box, name: item 0 -0.19, centre: [-0.115, 0.95, 3.1481], size: [0.15, 0.08, 0.1]}
  - {type: box, name: item 0 0.21, centre: [0.285, 0.95, 3.2654], size: [0.15, 0.08, 0.1]}
  - {type: box, name: item 0 0.44, centre: [0.49, 0.95, 3.2154], size: [0.1, 0.08, 0.1]}
  - {type: box, name: item 0 0.69, centre: [0.73, 0.93, 3.1093], size: [0.08, 0.12, 0.1]}
  - {type: box, name: item 1 -0.90, centre: [-0.84, 0.44, 3.1289], size: [0.12, 0.2, 0.1]}
  - {type: box, name: item 1 -0.70, centre: [-0.6, 0.465, 3.2121], size: [0.2, 0.15, 0.1]}
  - {type: box, name: item 1 -0.25, centre: [-0.2, 0.5, 3.2163], size: [0.1, 0.08, 0.1]}
  - {type: box, name: item 1 0.10, centre: [0.15, 0.465, 3.1195], size: [0.1, 0.15, 0.1]}
  - {type: box, name: item 1 0.45, centre: [0.49, 0.5, 3.2238], size: [0.08, 0.08, 0.1]}
  - {type: box, name: item 1 0.68, centre: [0.78, 0.44, 3.2554], size: [0.2, 0.2, 0.1]}
  - {type: box, name: item 2 -0.90, centre: [-0.8, -0.01, 3.1723], size: [0.2, 0.2, 0.1]}
  - {type: box, name: item 2 -0.62, centre: [-0.57, 0.03, 3.1164], size: [0.1, 0.12, 0.1]}
  - {type: box, name: item 2 -0.37, centre: [-0.27, -0.01, 3.275], size: [0.2, 0.2, 0.1]}
  - {type: box, name: item 2 0.08, centre: [0.155, 0.015, 3.2218], size: [0.15, 0.15, 0.1]}
  - {type: box, name: item 2 0.31, centre: [0.35, -0.01, 3.133], size: [0.08, 0.2, 0.1]}
  - {type: box, name: item 2 0.54, centre: [0.59, -0.01, 3.1843], size: [0.1, 0.2, 0.1]}
  - {type: box, name: item 3 -0.90, centre: [-0.86, -0.435, 3.168], size: [0.08, 0.15, 0.1]}
  - {type: box, name: item 3 -0.67, centre: [-0.57, -0.46, 3.216], size: [0.2, 0.2, 0.1]}
  - {type: box, name: item 3 -0.32, centre: [-0.28, -0.4, 3.2889], size: [0.08, 0.08, 0.1]}
  - {type: box, name: item 3 -0.09, centre: [-0.05, -0.4, 3.2462], size: [0.08, 0.08, 0.1]}
  - {type: box, name: item 3 0.14, centre: [0.24, -0.46, 3.1569], size: [0.2, 0.2, 0.1]}
  - {type: box, name: item 3 0.49, centre: [0.55, -0.4, 3.2881], size: [0.12, 0.08, 0.1]}
  - {type: box, name: item 3 0.76, centre: [0.81, -0.4, 3.1987], size: [0.1, 0.08, 0.1]}
