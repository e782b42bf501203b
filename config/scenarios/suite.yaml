# What `glassfuse eval` runs: each row simulates a scenario, runs one preset (plus overrides) and
# prints its precision, recall and mIoU beside the paper's (paper.tex, Tables I, II and III).
# Rows with compare_map (default for the mapping table) also run with map.enabled false and print
# that beside ("... without the map"): the pane map's effect (docs/map.md).
# Presets as in the paper's "Discussion and Limitations": 1 for single clear panes, 3 for the
# background and Vicon experiments, 2 for the real-world ones.
rows:
  # Table I: speckle detection and empty-space segmentation.
  - {id: head_on_clear, table: detection, compare_map: true, label: "Head-on (Clear)", scenario: head_on_clear.yaml, preset: preset1,
     paper: {precision: 92.3, recall: 96.0, miou: 82.5}}
  - {id: angled_clear, table: detection, compare_map: true, label: "Angled 5 deg (Clear)", scenario: angled_5_clear.yaml, preset: preset1,
     paper: {precision: 85.7, recall: 83.3, miou: 67.6}}
  - {id: head_on_background, table: detection, compare_map: true, label: "Head-on (Background)", scenario: head_on_background.yaml,
     preset: preset3, paper: {precision: 92.1, recall: 79.6, miou: 74.7}}
  - {id: angled_background, table: detection, compare_map: true, label: "Angled (Background)", scenario: angled_5_background.yaml,
     preset: preset3, paper: {precision: 100.0, recall: 41.3, miou: 41.8}}
  - {id: head_on_background_no_sonar, table: detection, compare_map: true, label: "Head-on (Bg w/o Sonar)", scenario: head_on_background.yaml,
     preset: preset3, set: {sonar.enabled: false, tracker.sonar_agreement_m: 0}, paper: {precision: 80.2, recall: 65.7, miou: 40.4}}
  - {id: angled_background_no_sonar, table: detection, compare_map: true, label: "Angled (Bg w/o Sonar)", scenario: angled_5_background.yaml,
     preset: preset3, set: {sonar.enabled: false, tracker.sonar_agreement_m: 0}, paper: {precision: 100.0, recall: 41.3, miou: 36.6}}
  # Single-pane mapping at steeper angles (qualitative in the paper).
  - {id: angled_10, table: detection, compare_map: true, label: "Angled 10 deg (Clear)", scenario: angled_10_clear.yaml, preset: preset1}
  - {id: angled_15, table: detection, compare_map: true, label: "Angled 15 deg (Clear)", scenario: angled_15_clear.yaml, preset: preset1}
  # Table II: glass detection and mapping.
  - {id: vicon_handheld, table: mapping, label: "Vicon Room (Handheld)", scenario: vicon_handheld.yaml, preset: preset3,
     paper: {precision: 87.6, recall: 85.7, miou: 66.8}}
  - {id: vicon_autonomous, table: mapping, label: "Vicon Room (Autonomous)", scenario: vicon_autonomous.yaml,
     preset: preset3, paper: {precision: 92.9, recall: 72.3, miou: 64.4}}
  - {id: half_glass_room, table: mapping, label: "Half-Glass Room", scenario: half_glass_room.yaml, preset: preset2,
     paper: {precision: 96.8, recall: 78.9, miou: 69.6}}
  - {id: glass_hallway, table: mapping, label: "Glass Hallway", scenario: glass_hallway.yaml, preset: preset2,
     paper: {precision: 82.6, recall: 62.0, miou: 55.7}}
  - {id: glass_perimeter, table: mapping, label: "Glass Perimeter", scenario: glass_perimeter.yaml, preset: preset2,
     paper: {precision: 91.2, recall: 50.4, miou: 48.4}}
  - {id: no_glass_room, table: mapping, label: "No glass (FP frames)", scenario: no_glass_room.yaml, preset: preset3}
  # Scenes an independent probe wrote from physics (2026-12-15), nothing tuned on them: columns before
  # open air (any glass is false, and a wall in the air), a partition seen from 3.3-4.4 m.
  - {id: colonnade_no_glass, table: mapping, label: "No glass: columns, open air", scenario: colonnade_no_glass.yaml,
     preset: preset3}
  - {id: far_partition, table: mapping, label: "Far partition 3.3-4.4 m", scenario: far_partition.yaml, preset: preset3}
  - {id: pitched_camera, table: mapping, label: "Camera 15 deg down, centred ROI", scenario: pitched_camera_window.yaml,
     preset: preset3}
  - {id: pitched_camera_roi, table: mapping, label: "Camera 15 deg down, roi.mount_pitch", scenario: pitched_camera_window.yaml,
     preset: preset3, set: {roi.mount_pitch_deg: 15}}
  # A second probe (2026-12-15, helper-27): a thin pole in open air (any glass is false: a clipped
  # end passed as a speckle), an office partition with manifestation bands at 1.0 and 1.5 m.
  - {id: pole_open_air, table: mapping, label: "No glass: 5 cm pole, open air", scenario: pole_open_air.yaml,
     preset: preset3}
  - {id: partition_with_bands, table: mapping, label: "Partition, manifestation bands", scenario: partition_with_bands.yaml,
     preset: preset3}
  # A third probe (2026-12-22, helper-30): 60/60 false frames before issue 25, now within its 30/60
  # (docs/results.md, "The parallax test"): what is left is the speckle stage's own detections of
  # items before their first parallax vote.
  - {id: shelving_no_glass, table: mapping, label: "No glass: open shelving, small items", scenario: shelving_no_glass.yaml,
     preset: preset3}
  # The pane map started from a prior map (docs/map.md, "A prior map"): the final map.yaml of an
  # earlier flight (prior_from, flown first from scratch) as map.prior_file. Each Vicon flight starts
  # from the OTHER flight's map: the same room and world frame (simulated poses are exact), another
  # seed, path jitter and frames, so no scored frame built its own prior. Each row also prints the
  # same flight with a map from scratch. The rows above stay the from-scratch numbers.
  - {id: vicon_handheld_prior, table: prior map, label: "Vicon Room (Handheld)", scenario: vicon_handheld.yaml,
     prior_from: vicon_autonomous.yaml, preset: preset3, paper: {precision: 87.6, recall: 85.7, miou: 66.8}}
  - {id: vicon_autonomous_prior, table: prior map, label: "Vicon Room (Autonomous)", scenario: vicon_autonomous.yaml,
     prior_from: vicon_handheld.yaml, preset: preset3, paper: {precision: 92.9, recall: 72.3, miou: 64.4}}
  # A wrong prior: the room changed since the handheld flight saved its map.
  - {id: prior_east_boarded, table: prior map, label: "Auto, east pane out, board before", scenario: vicon_autonomous_east_boarded.yaml,
     prior_from: vicon_handheld.yaml, preset: preset3}
  - {id: prior_east_removed, table: prior map, label: "Auto, east pane out, hole open", scenario: vicon_autonomous_east_removed.yaml,
     prior_from: vicon_handheld.yaml, preset: preset3}
  - {id: prior_east_moved, table: prior map, label: "Auto, east pane moved 1.5 m", scenario: vicon_autonomous_east_moved.yaml,
     prior_from: vicon_handheld.yaml, preset: preset3}
  # Table III: preset ablation on the Vicon autonomous flight, plus our own: fill mode and angle gain.
  - {id: ablation_preset1, table: ablation, label: "Vicon auto, preset 1", scenario: vicon_autonomous.yaml,
     preset: preset1, paper: {precision: 83.0, recall: 31.0, miou: 19.4}}
  - {id: ablation_preset2, table: ablation, label: "Vicon auto, preset 2", scenario: vicon_autonomous.yaml,
     preset: preset2, paper: {precision: 96.0, recall: 61.7, miou: 56.8}}
  - {id: ablation_preset3_no_sonar, table: ablation, label: "Vicon auto, preset 3 w/o sonar", scenario: vicon_autonomous.yaml,
     preset: preset3, set: {sonar.enabled: false, tracker.sonar_agreement_m: 0}, paper: {precision: 86.9, recall: 45.9, miou: 32.7}}
  - {id: ablation_preset3, table: ablation, label: "Vicon auto, preset 3", scenario: vicon_autonomous.yaml,
     preset: preset3, paper: {precision: 92.9, recall: 72.3, miou: 64.4}}
  - {id: ablation_paper_fill, table: ablation, label: "Vicon auto, preset 3, paper fill", scenario: vicon_autonomous.yaml,
     preset: preset3, set: {reprojection.mode: paper}}
  - {id: fill_paper_angled_15, table: ablation, label: "Angled 15 deg, paper fill", scenario: angled_15_clear.yaml,
     preset: preset1, set: {reprojection.mode: paper}}
  - {id: angle_gain_angled_bg, table: ablation, label: "Angled (Bg), sonar angle_gain 1", scenario: angled_5_background.yaml,
     preset: preset3, set: {sonar.angle_gain: 1.0}}
  - {id: ablation_hallway_no_incidence, table: ablation, compare_map: true, label: "Glass hallway, no incidence check",
     scenario: glass_hallway.yaml, preset: preset2, set: {incidence.max_angle_deg: 90}}
  - {id: ablation_no_sonar_agreement, table: ablation, compare_map: true, label: "Vicon auto, preset 3, no sonar agreement",
     scenario: vicon_autonomous.yaml, preset: preset3, set: {tracker.sonar_agreement_m: 0}}
  # Issue 9, distance sweeps (distance = perpendicular to the pane, 0.5 m bins).
  - {id: sweep_exp050, table: sweep, label: "Head-on sweep, R ~ d^-0.5", scenario: sweep_head_on_exp050.yaml,
     preset: preset1, modes: scale_modes, bins: distance}
  - {id: sweep_exp100, table: sweep, label: "Head-on sweep, R ~ d^-1", scenario: sweep_head_on_exp100.yaml,
     preset: preset1, modes: scale_modes, bins: distance}
  # A speckle law the pipeline was not told (2026-12-22): the exposure sets the halo's size. Expected to
  # fail in sonar mode, whose kernels and size check follow the configured law (30 d^-0.75), until
  # `glassfuse calibrate-speckle` has measured the sensor's (docs/results.md, "A law it was not told").
  - {id: sweep_small_speckle, table: sweep, label: "Head-on sweep, R = 12 d^-0.75", scenario: sweep_small_speckle.yaml,
     preset: preset1, modes: scale_modes, bins: distance}
  - {id: sweep_large_speckle, table: sweep, label: "Head-on sweep, R = 55 d^-0.5", scenario: sweep_large_speckle.yaml,
     preset: preset1, modes: scale_modes, bins: distance}
  # Issue 9, angles (|yaw| and |pitch| of the pane's normal in the camera frame, 5 deg bins).
  - {id: orbit_yaw, table: angle, label: "Orbit 1.5 m, yaw 0-20 deg", scenario: orbit_yaw_0_20.yaml, preset: preset1,
     modes: scale_modes, bins: yaw}
  - {id: orbit_pitch, table: angle, label: "Orbit 1.5 m, pitch 0-10 deg", scenario: orbit_pitch_0_10.yaml,
     preset: preset1, modes: scale_modes, bins: pitch}
  - {id: open_space_yaw8_pitch4, table: angle, label: "Open space, yaw 8 pitch 4", scenario: open_space_yaw8_pitch4.yaml,
     preset: preset1, modes: scale_modes, bins: distance}
  # Issue 9, scenes (preset 3 as for the paper's background scenes; by distance).
  - {id: thin_frame_1cm, table: scenes, label: "Thin frame 1 cm, wall behind", scenario: thin_frame_1cm.yaml,
     preset: preset3, modes: scale_modes, bins: distance}
  - {id: thin_frame_3cm, table: scenes, label: "Thin frame 3 cm, wall behind", scenario: thin_frame_3cm.yaml,
     preset: preset3, modes: scale_modes, bins: distance}
  - {id: open_space_head_on, table: scenes, label: "Open space, head-on", scenario: open_space_head_on.yaml,
     preset: preset3, modes: scale_modes, bins: distance}
  - {id: pane_larger_than_fov, table: scenes, label: "Pane larger than the FoV", scenario: pane_larger_than_fov.yaml,
     preset: preset3, modes: scale_modes, bins: distance}
  - {id: mullion_double_pane, table: scenes, label: "Two panes, 6 cm mullion", scenario: mullion_double_pane.yaml,
     preset: preset3, modes: scale_modes}
  - {id: glass_corridor, table: scenes, label: "Glass corridor (grazing)", scenario: glass_corridor.yaml,
     preset: preset2, modes: scale_modes}
  - {id: object_behind_pane, table: scenes, label: "Objects 3/8 cm behind pane", scenario: object_behind_pane.yaml,
     preset: preset3, modes: scale_modes, bins: distance}
  - {id: mirror_behind_glass, table: scenes, label: "Mirror behind glass", scenario: mirror_behind_glass.yaml,
     preset: preset3, modes: scale_modes, bins: distance}
  - {id: mirror_no_glass, table: scenes, label: "Mirror, no glass (FP frames)", scenario: mirror_no_glass.yaml,
     preset: preset3, modes: scale_modes}

  # Issue 25, close range under the physical sensor model (docs/simulator.md, "The physical sensor
  # model"): the speckle's size, core and halo come out of the image formation. By 0.5 m bin from
  # 0.3 to 4.0 m, each scale mode with and without the amplitude image (close_modes), preset 3 (the
  # default). The sweeps move one physical parameter to each end of its documented range on the
  # same approach; close_bloom moves two (a long exposure through a hazy lens: halos 2-3 R).
  - {id: close_head_on, table: close range, label: "Close head-on, physical", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance}
  - {id: close_angled_10, table: close range, label: "Close, pane 10 deg, physical", scenario: close_angled_10_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance}
  - {id: close_small_pane, table: close range, label: "Close, 35 cm pane in a door", scenario: close_small_pane_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance,
     expected_failure: "1.0-2.5 m: the paper's empty-space rectangles (the speckle's box again on each side) reach the frame of a pane narrower than about 7 R"}
  - {id: close_exposure_short, table: close range, label: "Close head-on, short exposure", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {white_saturation_range_m: 0.12},
     expected_failure: "precision: at a quarter of the exposure the 6 cm frame falls below the validity threshold past ~3 m, nothing bounds the empty region and the fill leaks out of the pane (P 49 %)"}
  - {id: close_exposure_long, table: close range, label: "Close head-on, long exposure", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {white_saturation_range_m: 0.5}}
  - {id: close_clean_lens, table: close range, label: "Close head-on, clean lens (eta 1 %)", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {scatter_fraction: 0.01}}
  - {id: close_hazy_lens, table: close range, label: "Close head-on, hazy lens (eta 15 %)", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {scatter_fraction: 0.15}}
  - {id: close_high_threshold, table: close range, label: "Close head-on, validity 2 % of full well", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {min_amplitude: 0.02},
     expected_failure: "sonar mode: the visible spot is a third of the configured law's R (a law it was not told: run calibrate-speckle); multi finds it, and its fill leaks where the frame is below the threshold"}
  - {id: close_thin_ring, table: close range, label: "Close head-on, validity 10 % (thin rings)", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {min_amplitude: 0.1},
     expected_failure: "as validity 2 %: the spot is far below the law (calibrate-speckle), and the frame fades past the threshold"}
  - {id: close_no_saturation, table: close range, label: "Close head-on, no full well", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {saturation: false}}
  - {id: close_no_multipath, table: close range, label: "Close head-on, no multipath", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {multipath_strength: 0}}
  - {id: close_bloom, table: close range, label: "Close head-on, long exposure, hazy lens", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {white_saturation_range_m: 0.6, scatter_fraction: 0.15}}
  - {id: close_double_glazing, table: close range, label: "Close head-on, double glazing 3 cm", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {double_glazing_gap_m: 0.03}}
  - {id: close_radius_law, table: close range, label: "Close head-on, radius law model", scenario: close_head_on_physical.yaml,
     preset: preset3, modes: close_modes, bins: distance, sensor: {model: radius_law}}
  # No glass under the physical model: a filled core must not make glass of a diffuse object.
  - {id: physical_no_glass_room, table: close range, label: "No glass room, physical (FP frames)", scenario: no_glass_room.yaml,
     preset: preset3, modes: close_modes, sensor: {model: physical}}
  - {id: physical_shelving, table: close range, label: "Open shelving, physical (FP frames)", scenario: shelving_no_glass.yaml,
     preset: preset3, modes: close_modes, sensor: {model: physical}}
  - {id: physical_pole, table: close range, label: "Pole in open air, physical (FP frames)", scenario: pole_open_air.yaml,
     preset: preset3, modes: close_modes, sensor: {model: physical}}

  # The pane map (docs/map.md) under imperfect odometry: 1 % of the distance travelled as drift.
  - {id: map_drift_1pct, table: ablation, label: "Vicon auto, 1 % odometry drift", scenario: vicon_autonomous.yaml,
     preset: preset3, odometry: {drift_fraction: 0.01}, compare_map: true}
  - {id: map_drift_1pct_yaw, table: ablation, label: "Vicon auto, 1 % + 1 deg/m drift",
     scenario: vicon_autonomous.yaml, preset: preset3, odometry: {drift_fraction: 0.01, yaw_drift_deg_per_m: 1.0},
     compare_map: true}
  # Openings in a known pane's wall (docs/map.md): the handheld flight without them, and two rooms
  # where the second north opening holds no glass: a doorway (must stay unfilled) and a window left
  # open (expected to fail: it reads as a pane of the wall).
  - {id: map_no_openings, table: ablation, label: "Vicon handheld, no openings", scenario: vicon_handheld.yaml,
     preset: preset3, set: {map.fill_openings: false}, compare_map: true}
  - {id: doorway_beside_pane, table: ablation, label: "Handheld, doorway beside pane", scenario: vicon_handheld_doorway.yaml,
     preset: preset3, compare_map: true}
  - {id: open_window_beside_pane, table: ablation, label: "Handheld, open window beside", scenario: vicon_handheld_open_window.yaml,
     preset: preset3, compare_map: true}

# Issue 9: families nothing was tuned on (docs/simulator.md), scored per distance or angle bin, once
# per override set of `modes` (rows above). The bin tables follow the main table; bins below R 90 %
# or mIoU 75 % get a figure (results/eval/figures/bins/).
mode_sets:
  # The speckle stage's scale handling (docs/pipeline.md): the paper's fixed kernel, sized by the
  # sonar range, or a bank of scales without sonar.
  scale_modes:
    - {speckle.scale_mode: fixed}
    - {speckle.scale_mode: sonar}
    - {speckle.scale_mode: multi}
  # Issue 25: each scale mode from depth alone and with the amplitude image (the physical model's).
  close_modes:
    - {speckle.scale_mode: fixed, cores.use_amplitude: false}
    - {speckle.scale_mode: fixed, cores.use_amplitude: true}
    - {speckle.scale_mode: sonar, cores.use_amplitude: false}
    - {speckle.scale_mode: sonar, cores.use_amplitude: true}
    - {speckle.scale_mode: multi, cores.use_amplitude: false}
    - {speckle.scale_mode: multi, cores.use_amplitude: true}
