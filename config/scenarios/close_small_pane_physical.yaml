name: close_small_pane_physical
description: >
  Issue 25 (physical sensor model): a small framed pane (0.35 x 0.35 m, a door's vision panel) in
  a wall 1.5 m wide, approached head-on from 2.5 m to 0.3 m. Close in, the speckle's halo reaches
  the pane's frame: the blob of returns at the pane's depth joins the frame and the wall.
seed: 2503
frames: 23
rate_hz: 10
sensor: {model: physical}
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 1.8]}
    - {t: 2.2, position: [0, 0, 4.0]}
objects:
  - type: wall
    name: door
    centre: [0, 0, 4.3]
    size: [1.0, 2.0]
    openings:
      - {offset: [0, 0], size: [0.35, 0.35], frame: 0.04}
  - {type: rectangle, name: floor, centre: [0, 1.0, 4], size: [8, 12], pitch_deg: 90}
