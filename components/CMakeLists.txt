# GlassFusionComponent: the pipeline wired to Fast DDS. Thin on purpose; the algorithm is glassfuse_core.
add_library(glassfuse_component STATIC
  process_skeleton.cpp
  glass_fusion_component.cpp
  node_parameters.cpp
  message_conversion.cpp
  compressed_conversion.cpp
  parameter_messages.cpp
  parameter_service.cpp
  parameter_client.cpp
  map_messages.cpp
  mapper_parameters.cpp
  mapper_component.cpp
  mapper_ros2_wire.cpp
  ros2_wire.cpp
  amplitude_pairing.cpp)
target_include_directories(glassfuse_component PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_component PUBLIC glassfuse_core glassfuse_map glassfuse_dds glassfuse_io glassfuse_codec glassfuse_occupancy
  glassfuse_ros_messages)
glassfuse_strict(glassfuse_component)
# Each builds its parameter table from file-local helpers of the same names (field, number, ...).
set_source_files_properties(node_parameters.cpp mapper_parameters.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
glassfuse_fuzz_coverage(glassfuse_component)
