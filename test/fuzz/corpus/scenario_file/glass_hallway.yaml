name: glass_hallway
description: >
  Paper, Table "Glass Detection and Mapping", "Glass Hallway": large panes along one side of a
  hallway, several with stickers; the drone looks ahead and now and then at the glass.
seed: 41
frames: 135
rate_hz: 10
trajectory:
  jitter: {position_m: 0.01, yaw_deg: 0.8, pitch_deg: 0.8}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.0], yaw_deg: 0}
    - {t: 1.5, position: [0, 0, 0.6], yaw_deg: 80}
    - {t: 3.0, position: [0, 0, 1.4], yaw_deg: 90}
    - {t: 4.0, position: [0, 0, 2.0], yaw_deg: 20}
    - {t: 5.0, position: [0, 0, 2.8], yaw_deg: 85}
    - {t: 6.5, position: [0, 0, 3.6], yaw_deg: 92}
    - {t: 7.5, position: [0, 0, 4.2], yaw_deg: 25}
    - {t: 8.5, position: [0, 0, 5.0], yaw_deg: 88}
    - {t: 10.0, position: [0, 0, 5.8], yaw_deg: 90}
    - {t: 11.0, position: [0, 0, 6.6], yaw_deg: 30}
    - {t: 12.0, position: [0, 0, 7.4], yaw_deg: 85}
    - {t: 13.5, position: [0, 0, 8.2], yaw_deg: 90}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.0, 5], size: [4, 16], pitch_deg: 90}
  - {type: rectangle, name: ceiling, centre: [0, -1.5, 5], size: [4, 16], pitch_deg: 90}
  - {type: rectangle, name: left wall, centre: [-1.1, -0.25, 5], size: [16, 2.5], yaw_deg: -90}
  - {type: rectangle, name: end wall, centre: [0, -0.25, 12], size: [2.2, 2.5]}
  - type: wall
    name: glass side
    centre: [1.3, -0.25, 5]
    size: [16, 2.5]
    yaw_deg: 90
    openings:
      - {offset: [5.4, 0.0], size: [1.5, 2.0], frame: 0.04}
      - {offset: [3.8, 0.0], size: [1.5, 2.0], frame: 0.04, stickers: [{centre: [0.0, 0.1], size: [0.5, 0.3]}]}
      - {offset: [2.2, 0.0], size: [1.5, 2.0], frame: 0.04}
      - {offset: [0.6, 0.0], size: [1.5, 2.0], frame: 0.04, stickers: [{centre: [0.1, 0.0], size: [0.4, 0.4]}]}
      - {offset: [-1.0, 0.0], size: [1.5, 2.0], frame: 0.04}
      - {offset: [-2.6, 0.0], size: [1.5, 2.0], frame: 0.04, stickers: [{centre: [-0.1, 0.0], size: [0.5, 0.5]}]}
  - {type: box, name: planter outside, centre: [2.6, 0.4, 3.0], size: [0.5, 1.2, 0.5]}
  - {type: box, name: bench outside, centre: [2.8, 0.6, 6.0], size: [0.5, 0.8, 1.2]}
