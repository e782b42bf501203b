name: partition_with_bands
description: >
  Office glass partition: 4 floor-to-ceiling modules (1.2 x 2.6 m, 4 cm frames) with frosted
  manifestation bands 10 cm tall across each pane at 1.0 m and 1.5 m above the floor. The drone approaches at
  1 m/s at 1.2 m height, descends to 1.0 m (mirror point on the lower band), climbs to 1.5 m (upper band),
  then flies sideways along the partition at 0.8 m/s across the mullion at x = 0. Lined up with a module's centre. Desks and a wall in the office behind.
seed: 2005
frames: 95
rate_hz: 10
trajectory:
  jitter: {position_m: 0.01, yaw_deg: 0.8, pitch_deg: 0.8}
  keyframes:
    - {t: 0.0, position: [0.6, 0.0, 0.0], pitch_deg: -3}
    - {t: 2.3, position: [0.6, 0.0, 2.3], pitch_deg: -4}
    - {t: 2.8, position: [0.6, 0.0, 2.5], pitch_deg: 6}
    - {t: 3.8, position: [0.6, 0.2, 2.5], pitch_deg: 0}
    - {t: 5.3, position: [0.6, 0.2, 2.5], pitch_deg: 1}
    - {t: 6.8, position: [0.6, -0.3, 2.5], pitch_deg: -1}
    - {t: 7.5, position: [0.6, -0.3, 2.5], pitch_deg: 0}
    - {t: 9.5, position: [-1.0, -0.3, 2.5], pitch_deg: 0, yaw_deg: 3}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.2, 3], size: [8, 12], pitch_deg: 90}
  - {type: rectangle, name: ceiling, centre: [0, -1.5, 3], size: [8, 12], pitch_deg: 90}
  - type: wall
    name: partition
    centre: [0, -0.15, 3.7]
    size: [5.0, 2.7]
    openings:
      - {offset: [-1.8, 0.0], size: [1.2, 2.6], frame: 0.04, stickers: [{centre: [0, 0.35], size: [1.1, 0.1]}, {centre: [0, -0.15], size: [1.1, 0.1]}]}
      - {offset: [-0.6, 0.0], size: [1.2, 2.6], frame: 0.04, stickers: [{centre: [0, 0.35], size: [1.1, 0.1]}, {centre: [0, -0.15], size: [1.1, 0.1]}]}
      - {offset: [0.6, 0.0], size: [1.2, 2.6], frame: 0.04, stickers: [{centre: [0, 0.35], size: [1.1, 0.1]}, {centre: [0, -0.15], size: [1.1, 0.1]}]}
      - {offset: [1.8, 0.0], size: [1.2, 2.6], frame: 0.04, stickers: [{centre: [0, 0.35], size: [1.1, 0.1]}, {centre: [0, -0.15], size: [1.1, 0.1]}]}
  - {type: box, name: desk 1, centre: [-1.0, 0.83, 5.0], size: [1.4, 0.75, 0.7]}
  - {type: box, name: desk 2, centre: [1.2, 0.83, 5.2], size: [1.4, 0.75, 0.7]}
  - {type: box, name: chair, centre: [0.2, 0.75, 4.6], size: [0.5, 0.9, 0.5]}
  - {type: rectangle, name: office back wall, centre: [0, -0.15, 6.8], size: [8, 2.7]}
