name: orbit_yaw_0_20
description: >
  Issue 9 angle family (not tuned on): the camera orbits a clear framed pane at 1.5 m, always looking
  at its centre, from head-on to 20 deg of yaw (the pane seen turned by 0-20 deg), five frames per
  5 deg. The far edge of the frame lies deeper than the speckle.
seed: 911
frames: 21
rate_hz: 10
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:  # on the circle of radius 1.5 m around the pane's centre (0, 0, 3)
    - {t: 0.0, position: [0.0, 0, 1.5], yaw_deg: 0}
    - {t: 0.5, position: [-0.1307, 0, 1.5057], yaw_deg: 5}
    - {t: 1.0, position: [-0.2605, 0, 1.5228], yaw_deg: 10}
    - {t: 1.5, position: [-0.3882, 0, 1.5511], yaw_deg: 15}
    - {t: 2.0, position: [-0.5130, 0, 1.5905], yaw_deg: 20}
objects:
  - {type: pane, name: pane, centre: [0, 0, 3.0], size: [1.2, 1.0], frame: 0.06}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
