# DDS tools around the node: dataset replay (the sensors' side), FusedDepth recording (the ground station's),
# the clean-up of Fast DDS's shared-memory files (shm_files.cpp, no DDS).
add_library(glassfuse_dds_tools STATIC dataset_replayer.cpp fused_recorder.cpp map_recorder.cpp mcap_recorder.cpp
  run_tracker.cpp fused_subscription.cpp scene_conversion.cpp seq_gap_counter.cpp sensor_outlet.cpp shm_files.cpp)
target_include_directories(glassfuse_dds_tools PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_dds_tools PUBLIC glassfuse_component glassfuse_io glassfuse_ros glassfuse_scene)
glassfuse_strict(glassfuse_dds_tools)
