name: sweep_large_speckle
description: >
  A head-on approach from 3.45 m to 0.55 m at 1 m/s (as sweep_head_on_exp100) with a speckle the
  pipeline's law does not predict: R = 55 / d^0.5 px, 1.8x the default law at 1 m and 2.4x it at 3 m:
  a halo falling off as 1/r^4 (exponent 0.5, the sweeps' lower bound) at 20x the default scene's
  exposure ((55/26)^(1/0.25)), so the core saturates out to 1.75 m * sqrt(20) = 7.8 m. Beyond ~1.5 m
  it is more than 2x the law's size: expected to fail there in sonar mode.
seed: 906
frames: 30
rate_hz: 10
speckle: {radius_px_at_1m: 55, exponent: 0.5, core_range_m: 7.8}
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.55]}
    - {t: 2.9, position: [0, 0, 3.45]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 4.0], size: [1.2, 1.0], frame: 0.06}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
