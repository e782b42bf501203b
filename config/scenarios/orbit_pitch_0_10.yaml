name: orbit_pitch_0_10
description: >
  Issue 9 angle family (not tuned on): the camera orbits a clear framed pane at 1.5 m in the
  vertical, looking at its centre, from head-on to 10 deg of pitch (looking up at it), eight frames
  per 5 deg.
seed: 912
frames: 16
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:  # on the circle of radius 1.5 m around the pane's centre (0, 0, 3); y is down
    - {t: 0.0, position: [0, 0.0, 1.5], pitch_deg: 0}
    - {t: 0.75, position: [0, 0.1307, 1.5057], pitch_deg: 5}
    - {t: 1.5, position: [0, 0.2605, 1.5228], pitch_deg: 10}
objects:
  - {type: pane, name: pane, centre: [0, 0, 3.0], size: [1.2, 1.0], frame: 0.06}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
