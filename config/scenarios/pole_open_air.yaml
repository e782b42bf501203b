name: pole_open_air
description: >
  No glass: a 5 cm pole 1.08 m tall (top 12 cm below camera height) in open air at camera height in a big hall (ceiling and walls beyond
  the ToF's range). Approach from 4.2 m at 1 m/s with attitude, brake, hover 1.0 m before it, slow sidestep.
seed: 2063
frames: 70
rate_hz: 10
trajectory:
  jitter: {position_m: 0.01, yaw_deg: 0.8, pitch_deg: 0.8}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.8]}
    - {t: 0.5, position: [0, 0, 1.0], pitch_deg: -8}
    - {t: 3.0, position: [0, 0, 3.5], pitch_deg: -5}
    - {t: 3.5, position: [0, 0, 3.9], pitch_deg: 9}
    - {t: 4.0, position: [0, 0, 4.0], pitch_deg: 0}
    - {t: 5.5, position: [0, 0, 4.0], pitch_deg: 1}
    - {t: 7.0, position: [0.5, 0, 4.0], pitch_deg: 0, yaw_deg: -4}
objects:
  - {type: rectangle, name: floor, centre: [0, 1.2, 6], size: [16, 24], pitch_deg: 90}
  - {type: rectangle, name: far wall, centre: [0, -1.8, 16], size: [16, 6]}

  - {type: box, name: sign pole, centre: [0, 0.66, 5.03], size: [0.05, 1.08, 0.05]}
