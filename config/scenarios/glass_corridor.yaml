name: glass_corridor
description: >
  Issue 9 family (expected to fail): a corridor of framed glass walls on both sides, 2 m apart,
  flown down the middle looking ahead with a slow +-20 deg yaw swing. The walls are seen at grazing
  angles (>= 62 deg off the optical axis): their mirror points are never in the image, so no
  speckle exists and glass pixels cannot be found by the method (recall ~0); what must hold is
  that nothing else is painted as glass.
seed: 961
frames: 30
rate_hz: 10
trajectory:
  jitter: {position_m: 0.005, yaw_deg: 0.3, pitch_deg: 0.3}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.0], yaw_deg: 0}
    - {t: 1.0, position: [0, 0, 1.0], yaw_deg: 20}
    - {t: 2.0, position: [0, 0, 2.0], yaw_deg: -20}
    - {t: 2.9, position: [0, 0, 2.9], yaw_deg: 0}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.0, 5], size: [4, 16], pitch_deg: 90}
  - {type: rectangle, name: end wall, centre: [0, -0.25, 9], size: [2.2, 2.5]}
  - type: wall
    name: left glass
    centre: [-1.0, -0.25, 4]
    size: [10, 2.5]
    yaw_deg: -90
    openings:
      - {offset: [-3.0, 0.0], size: [1.9, 2.0], frame: 0.05}
      - {offset: [-1.0, 0.0], size: [1.9, 2.0], frame: 0.05}
      - {offset: [1.0, 0.0], size: [1.9, 2.0], frame: 0.05}
      - {offset: [3.0, 0.0], size: [1.9, 2.0], frame: 0.05}
  - type: wall
    name: right glass
    centre: [1.0, -0.25, 4]
    size: [10, 2.5]
    yaw_deg: 90
    openings:
      - {offset: [-3.0, 0.0], size: [1.9, 2.0], frame: 0.05}
      - {offset: [-1.0, 0.0], size: [1.9, 2.0], frame: 0.05}
      - {offset: [1.0, 0.0], size: [1.9, 2.0], frame: 0.05}
      - {offset: [3.0, 0.0], size: [1.9, 2.0], frame: 0.05}
