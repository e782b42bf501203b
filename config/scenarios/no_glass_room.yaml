name: no_glass_room
description: >
  Not in the paper: an opaque room with furniture and dark (non-returning) patches, no glass at all.
  Every frame with a predicted glass pixel is a false-positive frame.
seed: 61
frames: 80
rate_hz: 10
trajectory:
  jitter: {position_m: 0.02, yaw_deg: 1.5, pitch_deg: 1.5}
  keyframes:
    - {t: 0.0, position: [0, 0, -1.0], yaw_deg: 0}
    - {t: 3.0, position: [0, 0, 1.0], yaw_deg: 30}
    - {t: 5.0, position: [0.8, 0, 0.6], yaw_deg: 120}
    - {t: 8.0, position: [-0.6, 0, -0.8], yaw_deg: 250}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.0, 0], size: [8, 8], pitch_deg: 90}
  - {type: rectangle, name: ceiling, centre: [0, -1.6, 0], size: [8, 8], pitch_deg: 90}
  - {type: rectangle, name: north, centre: [0, -0.3, 2.6], size: [6, 2.6]}
  - {type: rectangle, name: east, centre: [3.0, -0.3, 0], size: [5.2, 2.6], yaw_deg: 90}
  - {type: rectangle, name: south, centre: [0, -0.3, -2.6], size: [6, 2.6], yaw_deg: 180}
  - {type: rectangle, name: west, centre: [-3.0, -0.3, 0], size: [5.2, 2.6], yaw_deg: -90}
  - {type: box, name: cabinet, centre: [1.0, 0.3, 2.2], size: [0.8, 1.4, 0.5]}
  - {type: box, name: pillar, centre: [-1.2, -0.3, 0.8], size: [0.3, 2.6, 0.3]}
  - {type: box, name: table, centre: [1.6, 0.65, -1.0], size: [1.0, 0.7, 0.8]}
  # An open doorway: nothing returns through it, like a pane would not.
  - {type: box, name: lamp, centre: [-2.0, -0.6, -1.8], size: [0.2, 0.2, 0.2]}
