# Preset 3 (paper, Discussion and Limitations): the most robust, used in the Vicon flights,
# circularity 0.5, empty 0.3, sonar filter on. glassfuse's defaults.
glassfuse:
  ros__parameters:
    preset: preset3
    sonar:
      enabled: true  # remove pixels deeper than sonar range + margin
      margin_m: 0.1  # m, paper: 0.1
      angle_gain: 0.0  # 0 = the paper's constant margin
      max_age_s: 0.2  # s
    roi:
      width: 400  # px, centred
      height: 300  # px, centred
    speckle:
      r_bright: 21  # K_B radius, px
      r_in: 11  # K_R inner radius, px
      r_out: 21  # K_R outer radius, px
      score_min: 0.3
      score_max: 0.9
      peak_radius: 5  # px
      max_candidates: 16
    circularity:
      threshold: 0.5
      depth_band_m: 0.15  # m
      patch_radius: 42  # px
    empty_space:
      threshold: 0.3  # filled ratio of the 8 rectangles must be below
      cell_scale: 1.0
      gap_px: 2  # px
    tracker:
      required_count: 1  # confirmed when hits exceed this
      max_age_s: 0.5  # s
      gate_px: 40.0  # px
      gate_depth_m: 0.3  # m
      max_tracks: 32
    regions:
      min_area_px: 400  # px
      nms_overlap: 0.5
      probe_gap_px: 3  # px
    reprojection:
      mode: plane  # paper | plane
      gradient_gain: 1.0  # paper mode only
      max_depth_m: 10.0  # m
