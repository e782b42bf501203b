name: vicon_autonomous_east_moved
description: >
  The Vicon room of vicon_autonomous.yaml (same walls, world frame, path and jitter) after the east
  pane was moved 1.5 m along its wall: wall where it was, the pane beside it. For the prior-map
  rows: a map saved before has the pane in its old place.
seed: 22
frames: 140
rate_hz: 10
trajectory:
  jitter: {position_m: 0.02, yaw_deg: 1.5, pitch_deg: 1.5}
  keyframes:
    - {t: 0.0, position: [-1.2, 0, -0.2], yaw_deg: 0}
    - {t: 2.5, position: [-1.2, 0, 1.2], yaw_deg: 0}
    - {t: 3.5, position: [-0.6, 0, 1.1], yaw_deg: 0}
    - {t: 5.0, position: [0.3, 0, 1.2], yaw_deg: 0}
    - {t: 6.0, position: [0.6, 0, 0.6], yaw_deg: 90}
    - {t: 8.0, position: [1.6, 0, 0.0], yaw_deg: 90}
    - {t: 9.5, position: [0.8, 0, -0.6], yaw_deg: 180}
    - {t: 11.0, position: [0.0, 0, -1.2], yaw_deg: 180}
    - {t: 12.5, position: [-0.6, 0, -0.2], yaw_deg: 270}
    - {t: 14.0, position: [-1.6, 0, 0.6], yaw_deg: 270}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.0, 0], size: [8, 8], pitch_deg: 90}
  - {type: rectangle, name: ceiling, centre: [0, -1.6, 0], size: [8, 8], pitch_deg: 90}
  - type: wall
    name: north
    centre: [0, -0.3, 2.6]
    size: [6, 2.6]
    openings:
      - {offset: [-1.2, 0.2], size: [1.2, 1.3]}
      - {offset: [0.3, 0.2], size: [1.2, 1.3]}
  - type: wall
    name: east
    centre: [3.0, -0.3, 0]
    size: [5.2, 2.6]
    yaw_deg: 90
    openings:
      - {offset: [1.5, 0.2], size: [1.4, 1.3]}  # moved 1.5 m along the wall; wall where it was
  - type: wall
    name: south
    centre: [0, -0.3, -2.6]
    size: [6, 2.6]
    yaw_deg: 180
    openings:
      - {offset: [0.0, 0.2], size: [1.2, 1.3]}
  - type: wall
    name: west
    centre: [-3.0, -0.3, 0]
    size: [5.2, 2.6]
    yaw_deg: -90
    openings:
      - {offset: [0.6, 0.2], size: [1.2, 1.3]}
  # The lab outside the mock room, seen through the panes.
  - {type: box, name: outside north, centre: [0.3, 0.3, 3.6], size: [0.8, 1.4, 0.4]}
  - {type: box, name: outside east, centre: [3.7, 0.2, -0.2], size: [0.4, 1.6, 0.6]}
  - {type: box, name: outside south, centre: [0.2, 0.4, -3.4], size: [0.6, 1.2, 0.4]}
