name: far_partition
description: >
  Not in the paper, written by an independent probe (2026-12-15): an office glass partition (three floor-to-ceiling framed panes 1.3 m wide, 10 cm strips
  between) seen from 4.4 m to 3.3 m while the drone creeps towards it at 0.28 m/s, hovering jitter.
  Desks and a cabinet 1-2.5 m behind the partition. The panes are within the speckle's 4 m range
  from about 4.0 m on.
seed: 1702
frames: 40
rate_hz: 10
trajectory:
  jitter: {position_m: 0.01, yaw_deg: 0.5, pitch_deg: 0.5}
  keyframes:
    - {t: 0.0, position: [0.1, 0, -0.4]}
    - {t: 3.9, position: [0.1, 0, 0.7]}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.3, 3], size: [8, 14], pitch_deg: 90}
  - {type: rectangle, name: ceiling, centre: [0, -1.4, 3], size: [8, 14], pitch_deg: 90}
  - type: wall
    name: partition
    centre: [0, -0.05, 4.0]
    size: [4.6, 2.7]
    openings:
      - {offset: [-1.4, 0], size: [1.3, 2.7], frame: 0.05}
      - {offset: [0.0, 0], size: [1.3, 2.7], frame: 0.05}
      - {offset: [1.4, 0], size: [1.3, 2.7], frame: 0.05}
  - {type: box, name: desk left, centre: [-1.0, 0.93, 5.3], size: [1.4, 0.75, 0.7]}
  - {type: box, name: desk right, centre: [0.9, 0.93, 5.6], size: [1.4, 0.75, 0.7]}
  - {type: box, name: cabinet, centre: [0.2, 0.3, 6.5], size: [0.9, 2.0, 0.45]}
