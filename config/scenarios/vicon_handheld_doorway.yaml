name: vicon_handheld_doorway
description: >
  The Vicon handheld flight with the second north pane replaced by a doorway reaching the floor (no
  frame, no sill) beside the first pane: the floor runs before the wall under it, so it is not an
  opening of the pane's wall (docs/map.md, "Openings in a known wall") and must stay unfilled.
seed: 21
frames: 140
rate_hz: 10
trajectory:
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
      - {offset: [0.3, 0.5], size: [1.0, 1.6], glass: false, frame: 0.0}  # a doorway down to the floor
  - type: wall
    name: east
    centre: [3.0, -0.3, 0]
    size: [5.2, 2.6]
    yaw_deg: 90
    openings:
      - {offset: [0.0, 0.2], size: [1.4, 1.3]}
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
