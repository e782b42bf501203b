name: glass_perimeter
description: >
  Paper, Table "Glass Detection and Mapping", "Glass Perimeter": a central area walled by large panes,
  several of them with an opaque object less than 0.1 m behind the glass (too close for the sonar
  filter to remove, so it hides the speckle's empty surroundings).
seed: 51
frames: 145
rate_hz: 10
trajectory:
  jitter: {position_m: 0.01, yaw_deg: 0.8, pitch_deg: 0.8}
  keyframes:
    - {t: 0.0, position: [-1.5, 0, -0.4], yaw_deg: 0}
    - {t: 2.0, position: [-1.5, 0, 1.0], yaw_deg: 0}
    - {t: 3.0, position: [0.0, 0, 1.0], yaw_deg: 0}
    - {t: 4.5, position: [0.0, 0, 1.1], yaw_deg: 0}
    - {t: 5.5, position: [1.5, 0, 1.0], yaw_deg: 0}
    - {t: 6.5, position: [1.5, 0, 1.1], yaw_deg: 0}
    - {t: 7.5, position: [1.4, 0, 0.1], yaw_deg: 90}
    - {t: 9.0, position: [1.6, 0, -1.4], yaw_deg: 90}
    - {t: 10.0, position: [1.6, 0, 0.1], yaw_deg: 90}
    - {t: 11.0, position: [1.6, 0, 1.6], yaw_deg: 90}
    - {t: 12.0, position: [0.8, 0, -1.0], yaw_deg: 180}
    - {t: 13.5, position: [-0.8, 0, -1.2], yaw_deg: 180}
    - {t: 14.5, position: [0.8, 0, -1.2], yaw_deg: 180}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.0, 0], size: [10, 10], pitch_deg: 90}
  - {type: rectangle, name: ceiling, centre: [0, -1.6, 0], size: [10, 10], pitch_deg: 90}
  - type: wall
    name: north glass
    centre: [0, -0.3, 2.6]
    size: [6, 2.6]
    openings:
      - {offset: [-1.5, 0.0], size: [1.5, 2.2], frame: 0.05}
      - {offset: [0.0, 0.0], size: [1.5, 2.2], frame: 0.05}
      - {offset: [1.5, 0.0], size: [1.5, 2.2], frame: 0.05}
  - type: wall
    name: east glass
    centre: [3.0, -0.3, 0]
    size: [5.2, 2.6]
    yaw_deg: 90
    openings:
      - {offset: [-1.4, 0.0], size: [1.5, 2.2], frame: 0.05}
      - {offset: [0.1, 0.0], size: [1.5, 2.2], frame: 0.05}
      - {offset: [1.6, 0.0], size: [1.5, 2.2], frame: 0.05}
  - type: wall
    name: south glass
    centre: [0, -0.3, -2.6]
    size: [6, 2.6]
    yaw_deg: 180
    openings:
      - {offset: [-0.8, 0.0], size: [1.5, 2.2], frame: 0.05}
      - {offset: [0.8, 0.0], size: [1.5, 2.2], frame: 0.05}
  - {type: rectangle, name: west wall, centre: [-3.0, -0.3, 0], size: [5.2, 2.6], yaw_deg: -90}
  # Objects right behind panes (< 0.1 m): posters, shelving, a cabinet pressed to the glass.
  - {type: box, name: cabinet behind north centre, centre: [0.0, 0.2, 2.68], size: [1.0, 1.4, 0.1]}
  - {type: box, name: shelf behind east middle, centre: [3.08, 0.0, -0.1], size: [0.1, 1.6, 1.0]}
  - {type: box, name: poster behind south right, centre: [-0.8, -0.2, -2.66], size: [0.9, 1.2, 0.06]}
  - {type: box, name: plant outside north left, centre: [-1.5, 0.3, 3.6], size: [0.5, 1.3, 0.5]}
