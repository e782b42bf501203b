name: sweep_small_speckle
description: >
  A head-on approach from 3.45 m to 0.55 m at 1 m/s (as sweep_head_on_exp100) with a speckle the
  pipeline's law does not predict: R = 12 / d^0.75 px, 2.5x smaller than the default 30 / d^0.75. The
  halo's radius follows the reflected power times the exposure (docs/simulator.md), and the sensor's
  auto-exposure alone spans a factor of ten of that: this is the default scene's pane at 1/8 of its
  exposure ((12/26)^(1/0.375)), so the core saturates only inside 1.75 m * sqrt(1/8) = 0.62 m.
  Expected to fail at every distance in sonar mode (2.5x under the law), and beyond ~2.5 m (R about
  6 px, under the bank's smallest scale) in every mode.
seed: 905
frames: 30
rate_hz: 10
speckle: {radius_px_at_1m: 12, exponent: 0.75, core_range_m: 0.62}
trajectory:
  jitter: {position_m: 0.003, yaw_deg: 0.2, pitch_deg: 0.2}
  keyframes:
    - {t: 0.0, position: [0, 0, 0.55]}
    - {t: 2.9, position: [0, 0, 3.45]}
objects:
  - {type: pane, name: pane, centre: [0, 0, 4.0], size: [1.2, 1.0], frame: 0.06}
  - {type: rectangle, name: floor, centre: [0, 0.9, 4], size: [8, 10], pitch_deg: 90}
