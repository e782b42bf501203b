name: pitched_camera_window
description: >
  Not in the paper, written by an independent probe (2026-12-15): a camera mounted 15 deg down (to see the floor) on a drone flying at 1.4 m towards a
  framed window (1.4 x 1.4 m, sill at 0.9 m, 6 cm frame) with a radiator under it; cruise 1 m/s
  (nose 3 deg further down), braking (nose up 10 deg), hover 0.95 m before the pane. A neighbouring
  building 2.5 m beyond the window.
seed: 1707
frames: 40
rate_hz: 10
trajectory:
  jitter: {position_m: 0.01, yaw_deg: 0.5, pitch_deg: 0.5}
  keyframes:
    - {t: 0.0, position: [0.2, 0, 0.3], pitch_deg: -18}
    - {t: 2.0, position: [0.2, 0, 2.3], pitch_deg: -18}
    - {t: 2.5, position: [0.2, 0, 2.5], pitch_deg: -8}
    - {t: 3.0, position: [0.2, 0, 2.55], pitch_deg: -15}
    - {t: 4.0, position: [0.2, 0, 2.55], pitch_deg: -15}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.4, 2], size: [8, 10], pitch_deg: 90}
  - {type: rectangle, name: ceiling, centre: [0, -1.3, 2], size: [8, 10], pitch_deg: 90}
  - type: wall
    name: window wall
    centre: [0, 0.05, 3.5]
    size: [5, 2.7]
    openings:
      - {offset: [0, -0.25], size: [1.4, 1.4], frame: 0.06}
  - {type: box, name: radiator, centre: [0, 0.95, 3.42], size: [1.2, 0.6, 0.1]}
  - {type: rectangle, name: neighbour building, centre: [0, 0, 6.0], size: [12, 8]}
