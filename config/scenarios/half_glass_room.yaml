name: half_glass_room
description: >
  Paper, Table "Glass Detection and Mapping", "Half-Glass Room": one half of the room is windows, the
  other half opaque; stickers on some panes hide their speckles.
seed: 31
frames: 155
rate_hz: 10
trajectory:
  jitter: {position_m: 0.01, yaw_deg: 0.8, pitch_deg: 0.8}
  keyframes:
    - {t: 0.0, position: [-2.4, 0, 0.6], yaw_deg: 0}
    - {t: 1.5, position: [-2.4, 0, 1.5], yaw_deg: 0}
    - {t: 4.0, position: [-1.2, 0, 1.5], yaw_deg: 0}
    - {t: 6.5, position: [0.0, 0, 1.5], yaw_deg: 0}
    - {t: 9.0, position: [1.2, 0, 1.5], yaw_deg: 0}
    - {t: 11.5, position: [2.4, 0, 1.5], yaw_deg: 0}
    - {t: 12.5, position: [2.0, 0, 0.6], yaw_deg: 90}
    - {t: 14.0, position: [2.0, 0, -0.1], yaw_deg: 90}
    - {t: 15.5, position: [2.0, 0, 1.1], yaw_deg: 90}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.0, 0], size: [9, 9], pitch_deg: 90}
  - {type: rectangle, name: ceiling, centre: [0, -1.6, 0], size: [9, 9], pitch_deg: 90}
  - type: wall
    name: windows
    centre: [0, -0.3, 3.0]
    size: [7, 2.6]
    openings:
      - {offset: [-2.4, 0.1], size: [1.1, 1.5]}
      - {offset: [-1.2, 0.1], size: [1.1, 1.5]}
      - {offset: [0.0, 0.1], size: [1.1, 1.5], stickers: [{centre: [0.0, 0.0], size: [0.25, 0.25]}]}
      - {offset: [1.2, 0.1], size: [1.1, 1.5]}
      - {offset: [2.4, 0.1], size: [1.1, 1.5], stickers: [{centre: [0.15, -0.05], size: [0.3, 0.25]}]}
  - type: wall
    name: east windows
    centre: [3.5, -0.3, 0.5]
    size: [5, 2.6]
    yaw_deg: 90
    openings:
      - {offset: [-0.6, 0.1], size: [1.1, 1.5]}
      - {offset: [0.6, 0.1], size: [1.1, 1.5]}
  - {type: rectangle, name: opaque south, centre: [0, -0.3, -2.0], size: [7, 2.6], yaw_deg: 180}
  - {type: rectangle, name: opaque west, centre: [-3.5, -0.3, 0.5], size: [5, 2.6], yaw_deg: -90}
  - {type: box, name: desk, centre: [1.6, 0.65, -1.2], size: [1.2, 0.7, 0.6]}
  - {type: box, name: tree outside, centre: [-0.8, -0.2, 4.6], size: [0.6, 2.0, 0.6]}
