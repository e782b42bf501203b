include(GoogleTest)

function(glassfuse_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest)
  glassfuse_strict(${name})
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")  # support/, shared fixtures
  # Tests run from the build tree but read the shipped config.
  target_compile_definitions(${name} PRIVATE GLASSFUSE_CONFIG_DIR="${GLASSFUSE_CONFIG_DIR}")
  # Each build tree's tests write under their own temp directory (::testing::TempDir() reads
  # TEST_TMPDIR): a plain and a sanitizer suite, or two clones, running at once on one machine
  # removed each other's fixed-name folders under /tmp.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 120 ENVIRONMENT "TEST_TMPDIR=${GLASSFUSE_TEST_TMPDIR}")
endfunction()
set(GLASSFUSE_TEST_TMPDIR "${CMAKE_BINARY_DIR}/test-tmp")
file(MAKE_DIRECTORY "${GLASSFUSE_TEST_TMPDIR}")

glassfuse_test(test_dds_roundtrip SOURCES dds/test_roundtrip.cpp LIBS glassfuse_dds GTest::gtest_main)
glassfuse_test(test_dds_transports SOURCES dds/test_transports.cpp LIBS glassfuse_dds)
glassfuse_test(test_dds_slow_start SOURCES dds/test_slow_start_warning.cpp LIBS glassfuse_dds GTest::gtest_main)

glassfuse_test(test_core
  SOURCES core/test_speckle_detector.cpp core/test_speckle_scales.cpp core/test_verification.cpp core/test_tracker.cpp
          core/test_reprojection.cpp core/test_sonar_filter.cpp core/test_pipeline.cpp core/test_fill_amplitude.cpp core/test_parameters.cpp
          core/test_speckle_incidence.cpp core/test_speckle_size.cpp core/test_speckle_island.cpp core/test_speckle_budget.cpp core/test_speckle_cores.cpp core/test_empty_regions.cpp
          core/test_outer_contours.cpp core/test_span_flood.cpp core/test_depth_image.cpp core/test_roi.cpp core/test_median.cpp core/test_nearest_name.cpp
  LIBS glassfuse_core GTest::gtest_main)
glassfuse_test(test_io SOURCES io/test_parameter_file.cpp io/test_scenario_file.cpp io/test_dataset.cpp io/test_input_limits.cpp io/test_output_safety.cpp
          io/test_dataset_amplitude.cpp
  LIBS glassfuse_io GTest::gtest_main)
target_include_directories(test_io PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
glassfuse_test(test_occupancy SOURCES occupancy/test_occupancy_map.cpp occupancy/test_map_metric.cpp
  LIBS glassfuse_tools GTest::gtest_main)
glassfuse_test(test_map SOURCES map/test_camera_motion.cpp map/test_pane_map.cpp map/test_pane_parallax.cpp map/test_map_retraction.cpp map/test_map_stage.cpp map/test_map_fill.cpp map/test_prior_map.cpp map/test_wall_openings.cpp LIBS glassfuse_tools GTest::gtest_main)
glassfuse_test(test_offline SOURCES tools/test_offline_regression.cpp tools/test_eval_bins.cpp tools/test_close_range.cpp
  tools/test_eval_figure.cpp LIBS glassfuse_tools GTest::gtest_main)
glassfuse_test(test_simulator SOURCES sim/test_speckle_model.cpp sim/test_camera_roll.cpp sim/test_tof_sensor.cpp LIBS glassfuse_io GTest::gtest_main)

glassfuse_test(test_codec SOURCES codec/test_codec.cpp LIBS glassfuse_codec glassfuse_sim glassfuse_io PkgConfig::ZSTD GTest::gtest_main)
# The Foxglove WebSocket server (src/foxglove) against websocketpp's own client on 127.0.0.1.
glassfuse_test(test_foxglove SOURCES foxglove/test_foxglove_server.cpp LIBS glassfuse_foxglove nlohmann_json::nlohmann_json GTest::gtest_main)
target_include_directories(test_foxglove SYSTEM PRIVATE "${WEBSOCKETPP_INCLUDE_DIR}" "${ASIO_INCLUDE_DIR}")
target_compile_definitions(test_foxglove PRIVATE ASIO_STANDALONE _WEBSOCKETPP_CPP11_STL_)
# `glassfuse foxglove` with node, bridge and replay as processes, read by tools/foxglove-check.
find_program(GLASSFUSE_NODE_JS node)
if(GLASSFUSE_NODE_JS)
  # Its own timeout: it simulates and processes a 90-frame flight before the live part (~70 s here,
  # several times that under CI's ASan build; one at a time, so that two simulations do not share the cores).
  add_executable(test_foxglove_interop foxglove/test_foxglove_interop.cpp)
  target_link_libraries(test_foxglove_interop PRIVATE glassfuse_io nlohmann_json::nlohmann_json GTest::gtest_main GTest::gtest)
  glassfuse_strict(test_foxglove_interop)
  target_include_directories(test_foxglove_interop PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(test_foxglove_interop PRIVATE GLASSFUSE_CONFIG_DIR="${GLASSFUSE_CONFIG_DIR}")
  gtest_discover_tests(test_foxglove_interop DISCOVERY_TIMEOUT 30 PROPERTIES TIMEOUT 1500 RESOURCE_LOCK foxglove_interop ENVIRONMENT "TEST_TMPDIR=${GLASSFUSE_TEST_TMPDIR}")
  target_compile_definitions(test_foxglove_interop PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>" GLASSFUSE_NODE="${GLASSFUSE_NODE_JS}"
    GLASSFUSE_FOXGLOVE_CHECK="${PROJECT_SOURCE_DIR}/tools/foxglove-check/foxglove-check.mjs")
  add_dependencies(test_foxglove_interop glassfuse)
endif()
glassfuse_test(test_seq_gap_counter SOURCES dds_tools/test_seq_gap_counter.cpp LIBS glassfuse_dds_tools GTest::gtest_main)
# Fast DDS's shared-memory files and `glassfuse shm-clean`, on fake files in the test's own folder (never /dev/shm).
glassfuse_test(test_shm_files SOURCES dds_tools/test_shm_files.cpp LIBS glassfuse_dds_tools GTest::gtest_main)
target_compile_definitions(test_shm_files PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>")
add_dependencies(test_shm_files glassfuse)

# The ground link under Fast DDS's fault injection (10 % / 30 % loss, 20 ms delay; once secured): ~35 s.
glassfuse_test(test_lossy_link SOURCES link/test_lossy_link.cpp LIBS glassfuse_dds_tools glassfuse_sim glassfuse_io
  glassfuse_security)

glassfuse_test(test_component SOURCES component/test_component.cpp component/test_node_input_limits.cpp
  component/test_remote_stream.cpp component/test_amplitude_input.cpp component/test_parameter_disclosure.cpp
  LIBS glassfuse_component glassfuse_dds_tools GTest::gtest_main)
target_include_directories(test_component PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
# The node's streams through real transports on one host (intraprocess delivery off): ~5 s.
glassfuse_test(test_node_transports SOURCES component/test_node_transports.cpp LIBS glassfuse_component glassfuse_dds_tools)
glassfuse_test(test_component_map SOURCES component/test_component_map.cpp LIBS glassfuse_component GTest::gtest_main)
target_include_directories(test_component_map PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
glassfuse_test(test_mapper SOURCES component/test_mapper.cpp LIBS glassfuse_component GTest::gtest_main)
glassfuse_test(test_process_skeleton SOURCES component/test_process_skeleton.cpp LIBS glassfuse_component GTest::gtest_main)
glassfuse_test(test_two_processes SOURCES component/test_two_processes.cpp LIBS glassfuse_component GTest::gtest_main)
# The node's memory after an oversized frame, on a real node process over UDP and shared memory.
glassfuse_test(test_node_memory SOURCES component/test_node_memory.cpp LIBS glassfuse_component GTest::gtest_main)
target_include_directories(test_node_memory PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(test_node_memory PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>")
add_dependencies(test_node_memory glassfuse)
target_include_directories(test_two_processes PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(test_two_processes PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>")
add_dependencies(test_two_processes glassfuse)
# DDS-Security (docs/security.md): the keystore library, then a secured node process and peers of
# every role, unauthenticated, from another CA or expired (domains 213-219, localhost only).
glassfuse_test(test_security_keystore SOURCES security/test_keystore.cpp LIBS glassfuse_security GTest::gtest_main)
glassfuse_test(test_secure_node SOURCES security/test_secure_node.cpp
  LIBS glassfuse_security glassfuse_component glassfuse_dds_tools GTest::gtest_main)
target_compile_definitions(test_secure_node PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>")
add_dependencies(test_secure_node glassfuse)

# ROS interop: bag readers on real recordings (test/data/ros), import, MCAP round trips and an
# independent MCAP reader/writer (node + npm packages in tools/mcap-check, test-only), and ROS 1 bags
# written by Debian's python3-rosbag (tools/rosbag-write, test-only).
# Debian's python, whose dist-packages hold python3-rosbag (a pyenv or venv python3 on PATH does not).
set(GLASSFUSE_SYSTEM_PYTHON "/usr/bin/python3" CACHE FILEPATH "Debian's python3 for test-only interop tools")
# sqlite3 itself: the tests edit copies of a real rosbag2 database.
pkg_check_modules(TEST_SQLITE3 REQUIRED IMPORTED_TARGET sqlite3)
glassfuse_test(test_ros SOURCES ros/test_bag_readers.cpp ros/test_import.cpp ros/test_mcap_interop.cpp ros/test_hostile_sizes.cpp
          ros/test_rosbag_interop.cpp ros/test_import_amplitude.cpp ros/test_scene_channels.cpp ros/test_import_poses.cpp
  LIBS glassfuse_ros glassfuse_tools glassfuse_scene PkgConfig::TEST_SQLITE3 GTest::gtest_main)
target_compile_definitions(test_ros PRIVATE GLASSFUSE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GLASSFUSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GLASSFUSE_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tools/mcap-check/mcap-check.mjs"
  GLASSFUSE_ROSBAG_WRITE="${PROJECT_SOURCE_DIR}/tools/rosbag-write/write_bag.py"
  GLASSFUSE_SYSTEM_PYTHON="${GLASSFUSE_SYSTEM_PYTHON}")
# `glassfuse info` (src/info) on the real recordings, checked against python3-rosbag and the .db3's tables.
glassfuse_test(test_info SOURCES info/test_recording_info.cpp LIBS glassfuse_info GTest::gtest_main)
target_compile_definitions(test_info PRIVATE GLASSFUSE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GLASSFUSE_SYSTEM_PYTHON="${GLASSFUSE_SYSTEM_PYTHON}"
  GLASSFUSE_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tools/mcap-check/mcap-check.mjs")
glassfuse_test(test_ros2_wire SOURCES ros/test_ros2_wire.cpp ros/test_ros2_amplitude.cpp LIBS glassfuse_dds_tools glassfuse_tools GTest::gtest_main)
target_include_directories(test_ros2_wire PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
# The shipped ROS 2 package (ros2/glassfuse_msgs, built only by colcon) against the IDL we compile.
glassfuse_test(test_glassfuse_msgs SOURCES ros/test_glassfuse_msgs.cpp LIBS GTest::gtest_main)
target_compile_definitions(test_glassfuse_msgs PRIVATE GLASSFUSE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
glassfuse_test(test_ros_dds SOURCES ros/test_mcap_recorder.cpp LIBS glassfuse_dds_tools GTest::gtest_main)
target_include_directories(test_ros_dds PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(test_ros_dds PRIVATE GLASSFUSE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GLASSFUSE_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tools/mcap-check/mcap-check.mjs")
# The ROS 2 wire against Cyclone DDS: the node in a child process, tools/cyclone-ros2-check (built
# when Cyclone DDS is found, see the top CMakeLists) as a ROS 2 driver + viewer in another.
if(TARGET cyclone-ros2-check)
  glassfuse_test(test_ros2_cyclone SOURCES ros/test_ros2_cyclone.cpp LIBS GTest::gtest_main)
  target_compile_definitions(test_ros2_cyclone PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>"
    CYCLONE_ROS2_CHECK="$<TARGET_FILE:cyclone-ros2-check>" CYCLONE_OCTOMAP_CHECK="$<TARGET_FILE:cyclone-octomap-check>")
  add_dependencies(test_ros2_cyclone glassfuse cyclone-ros2-check cyclone-octomap-check)
endif()
# DDS-Security across vendors: a Cyclone DDS ground station with a glassfuse-made enclave.
if(TARGET cyclone-secure-check)
  glassfuse_test(test_security_cyclone SOURCES security/test_security_cyclone.cpp
    LIBS glassfuse_security glassfuse_component GTest::gtest_main)
  target_compile_definitions(test_security_cyclone PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>"
    CYCLONE_SECURE_CHECK="$<TARGET_FILE:cyclone-secure-check>")
  add_dependencies(test_security_cyclone glassfuse cyclone-secure-check)
endif()
# Crash-safe recording and stoppable replay, with real child processes (the `glassfuse` binary).
glassfuse_test(test_dds_tools_safety SOURCES dds_tools/test_recording_safety.cpp dds_tools/test_replay_safety.cpp
          dds_tools/test_cli_refusals.cpp dds_tools/test_record_loss.cpp
  LIBS glassfuse_dds_tools GTest::gtest_main)
target_include_directories(test_dds_tools_safety PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(test_dds_tools_safety PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>")
add_dependencies(test_dds_tools_safety glassfuse)

# The `glassfuse` binary's usage as a newcomer meets it (issue 29): --version, suggestions, info, --params.
glassfuse_test(test_cli_usage SOURCES cli/test_cli_usage.cpp LIBS glassfuse_io GTest::gtest_main)
target_compile_definitions(test_cli_usage PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>"
  GLASSFUSE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  GLASSFUSE_MCAP_CHECK="${PROJECT_SOURCE_DIR}/tools/mcap-check/mcap-check.mjs")
add_dependencies(test_cli_usage glassfuse)

glassfuse_test(test_cli_progress SOURCES cli/test_progress.cpp LIBS GTest::gtest_main)
target_include_directories(test_cli_progress PRIVATE "${PROJECT_SOURCE_DIR}/src")

# The allocation counter interposes malloc, which the sanitizers own: benchmarks skip that build.
if(GLASSFUSE_BUILD_BENCHMARKS AND NOT GLASSFUSE_SANITIZE)
  add_subdirectory(bench)
endif()
