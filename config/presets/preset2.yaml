# Preset 2 (paper, Discussion and Limitations): the strict real-world preset,
# circularity 0.56, empty 0.07, sonar filter on.
glassfuse:
  ros__parameters:
    preset: preset2
    sonar:
      enabled: true  # remove pixels deeper than sonar range + margin
      margin_m: 0.1  # m, paper: 0.1
      angle_gain: 0.0  # 0 = the paper's constant margin
      max_age_s: 0.2  # s
    roi:
      width: 400  # px, centred
      height: 300  # px, centred
      mount_pitch_deg: 0.0  # deg, positive nose down: the ROI moves up by fy tan(pitch)
    speckle:
      scale_mode: sonar  # fixed (the paper's kernel) | sonar (bank sized by the sonar range) | multi
      radius_at_1m_px: 30.0  # radius law R = C d^-p, px at 1 m (glassfuse calibrate-speckle)
      radius_exponent: 0.75  # p, optics: 0.5-1
      radius_tolerance: 1.6  # sonar mode: scales within this factor of R(range)
      min_radius_px: 8.0  # px, smallest speckle of the bank
      max_radius_px: 45.0  # px, largest speckle of the bank
      scales_per_octave: 3
      kernel_fill: 0.82  # speckle radius / r_B a scale is sized for
      r_bright: 21  # K_B radius, px
      r_in: 11  # K_R inner radius, px
      r_out: 21  # K_R outer radius, px
      score_min: 0.3
      score_max: 0.9
      peak_radius: 5  # px
      max_candidates: 64  # blobs measured per frame, most isolated pairs first (docs/pipeline.md, "Pairs"; was 16)
    cores:  # a speckle's saturated core put back before the kernels (docs/pipeline.md, "Saturated cores")
      enabled: true
      use_amplitude: true  # read saturation from the amplitude image when the frame has one
      saturated_at: 65535  # amplitude counts of a saturated pixel (the driver's full scale)
      max_radius_px: 90.0  # depth only: a larger hole is no core, px
      rim_agreement_m: 0.25  # depth only: the hole's rim within this of the sonar range, m
      min_pixels: 3  # a smaller core is no candidate of its own
      min_hole_share: 0.15  # depth only: a round hole's radius / R to be a candidate of its own (not dropouts)
      min_ring_fill: 0.75  # a cored speckle's disk ends at the first ring less filled than this
      halo_factor: 4.5  # its disk may be up to this times the radius law's R (the halo)
      specular_contrast: 4.0  # with amplitude: brightest pixel / median of the blob's returns, at least (0 = off)
    circularity:
      threshold: 0.56
      depth_band_m: 0.15  # m
      patch_radius: 42  # px
      close_fraction: 0.1  # outline closed by this fraction of the kernel radius (0 = paper)
    incidence:  # a speckle's returns face the camera (docs/pipeline.md); the same in every preset
      max_angle_deg: 30.0  # deg between the blob's plane and its ray; 90 = off
      min_returns: 12  # fewer: not measured, passes
    empty_space:
      threshold: 0.07  # filled ratio of the 8 rectangles must be below
      cell_scale: 1.0
      gap_px: 2  # px
    tracker:
      required_count: 1  # confirmed when hits exceed this
      max_age_s: 0.5  # s
      gate_px: 40.0  # px
      gate_depth_m: 0.3  # m
      max_tracks: 32
      sonar_agreement_m: 0.1  # m: a speckle at the sonar's range is confirmed at once (not in the paper; 0 = off)
    regions:
      min_area_px: 400  # px
      nms_overlap: 0.5
      nms_min_fill: 0.5  # only compact regions are merged
      probe_gap_px: 3  # px
    plane_cut:
      enabled: true  # bound a confirmed pane's region by its plane
      margin_m: 0.05  # m behind the plane that still bounds the pane
      max_range_m: 4.0  # m, the ToF's range
    reprojection:
      mode: plane  # paper | plane
      gradient_gain: 1.0  # paper mode only
      max_depth_m: 10.0  # m
      enclosed_returns: true  # returns enclosed by the fill on the pane or at the speckle's range are glass
      enclosed_max_fill: 0.5  # ...where at most this share of their 5x5 neighbourhood returns (sparse)
      halo_radius_factor: 4.0  # ...or, at the speckle's range, within this many blob radii of it (its halo)
      edge_spill_ratio: 0.5  # with amplitude: a return beside the fill below this share of its surface's is a mixed pixel, glass
      scatter_amplitude_ratio: 0.1  # with amplitude: an enclosed return below this share of the frame's is stray light, glass
    map:  # the pane map (docs/map.md); the same in every preset
      enabled: true  # needs poses; without them nothing changes
      confirm_count: 3  # observations before a pane is drawn
      angle_gate_deg: 10.0
      distance_gate_m: 0.15  # m
      overlap_margin_m: 0.2  # m
      max_pose_age_s: 0.1  # s
      depth_margin_m: 0.1  # m
      contradiction_fraction: 0.5
      drop_count: 4  # contradicting frames in a row
      min_view_pixels: 400  # px
      max_depth_m: 4.0  # m, the ToF's range
      max_panes: 64
      tentative_max_age_s: 5.0  # s
      max_weight: 20.0
      parallax_min_deg: 2.0  # deg; the parallax test (specular spot or diffuse thing); 0 = off
      parallax_drift_deg_per_m: 1.0  # deg/m; the odometry's orientation drift it allows for
      parallax_horizon_m: 1.0  # m; a pane waits for its parallax vote if it would come within this much flight; 0 = no wait
      parallax_position_noise_m: 0.005  # m; the poses' jitter: the wait's rate is read from baselines it cannot fake
      sonar_half_angle_deg: 10.0  # the sonar check (MB1020 beam); 0 = off
      fill_openings: true  # openings a confirmed pane's wall encloses are glass too
      opening_rim_fraction: 0.75  # of the rim, and of the columns above and below: the wall
      opening_max_incidence_deg: 70.0  # deg
      publish_period_s: 1.0  # s, the node's GlassMap
      reset: false  # a trigger: true clears the map (prior panes included)
      prior_file: ""  # a map.yaml of an earlier flight to start from; "" = none (docs/map.md)
