# Files: parameter files (yaml-cpp), dataset folders (PNG, CSV, YAML).
add_library(glassfuse_io STATIC parameter_file.cpp dataset.cpp scenario_file.cpp frame_truth.cpp
  yaml_limits.cpp atomic_file.cpp safe_paths.cpp scene_file.cpp map_file.cpp echoed.cpp output_rule.cpp dataset_id.cpp
  bag_origin.cpp)
target_link_libraries(glassfuse_io PUBLIC glassfuse_core glassfuse_map glassfuse_sim yaml-cpp opencv_imgcodecs)
glassfuse_strict(glassfuse_io)
glassfuse_fuzz_coverage(glassfuse_io)
