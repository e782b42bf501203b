name: colonnade_no_glass
description: >
  Not in the paper, written by an independent probe (2026-12-15), no glass at all: a covered walkway's edge, a row of 0.25 m square columns on 1.8 m
  centres, opening onto a courtyard whose far side is beyond the ToF's range (the courtyard floor
  returns up to 4 m). The drone approaches from 4.6 m to 3.4 m of the columns aiming between two of
  them, then slides left until a column is on its axis. Any glass is a false positive; glass
  between the columns is a wall where there is open air.
seed: 1708
frames: 45
rate_hz: 10
trajectory:
  jitter: {position_m: 0.01, yaw_deg: 0.5, pitch_deg: 0.5}
  keyframes:
    - {t: 0.0, position: [0.9, 0, -0.6]}
    - {t: 2.4, position: [0.9, 0, 0.6]}
    - {t: 4.4, position: [0.0, 0, 0.7]}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.3, 5], size: [14, 14], pitch_deg: 90}
  - {type: rectangle, name: walkway roof, centre: [0, -1.5, 1.0], size: [14, 6], pitch_deg: 90}
  - {type: box, name: column -2, centre: [-3.6, -0.1, 4.0], size: [0.25, 2.8, 0.25]}
  - {type: box, name: column -1, centre: [-1.8, -0.1, 4.0], size: [0.25, 2.8, 0.25]}
  - {type: box, name: column 0, centre: [0.0, -0.1, 4.0], size: [0.25, 2.8, 0.25]}
  - {type: box, name: column 1, centre: [1.8, -0.1, 4.0], size: [0.25, 2.8, 0.25]}
  - {type: box, name: column 2, centre: [3.6, -0.1, 4.0], size: [0.25, 2.8, 0.25]}
  - {type: box, name: beam, centre: [0, -1.4, 4.0], size: [14, 0.2, 0.25]}
