name: close_angled_10_physical
description: >
  Issue 25 (physical sensor model, nothing tuned on): the head-on approach of
  close_head_on_physical with the pane turned 10 deg in yaw about its centre: the speckle sits
  fx tan 10 deg = 106 px off the image's centre, and the perpendicular distance shrinks from 3.9
  to 0.3 m as the camera flies along its optical axis.
seed: 2502
frames: 38
rate_hz: 10
sensor: {model: physical}
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.3]}
    - {t: 3.7, position: [0, 0, 4.0]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 4.3], size: [1.6, 1.0], frame: 0.06, yaw_deg: 10}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 12], pitch_deg: 90}
