# Benchmarks: built by CI, judged by nobody but scripts/bench (see docs/performance.md).
find_package(benchmark REQUIRED)
add_library(glassfuse_bench_frames STATIC bench_frames.cpp)
target_link_libraries(glassfuse_bench_frames PUBLIC glassfuse_io glassfuse_sim)
target_compile_definitions(glassfuse_bench_frames PRIVATE GLASSFUSE_CONFIG_DIR="${GLASSFUSE_CONFIG_DIR}")
glassfuse_strict(glassfuse_bench_frames)

add_executable(bench_pipeline bench_pipeline.cpp allocation_counter.cpp)
target_link_libraries(bench_pipeline PRIVATE glassfuse_core glassfuse_bench_frames benchmark::benchmark)
glassfuse_strict(bench_pipeline)

add_executable(bench_system bench_system.cpp)
target_link_libraries(bench_system PRIVATE glassfuse_component glassfuse_dds_tools glassfuse_security glassfuse_bench_frames CLI11::CLI11 yaml-cpp)
target_include_directories(bench_system PRIVATE "${PROJECT_SOURCE_DIR}/test")
target_compile_definitions(bench_system PRIVATE GLASSFUSE_CLI="$<TARGET_FILE:glassfuse>")
add_dependencies(bench_system glassfuse)
glassfuse_strict(bench_system)

add_executable(bench_map bench_map.cpp)
target_link_libraries(bench_map PRIVATE glassfuse_map benchmark::benchmark)
target_include_directories(bench_map PRIVATE "${PROJECT_SOURCE_DIR}/test")
glassfuse_strict(bench_map)

add_executable(bench_link bench_link.cpp)
target_link_libraries(bench_link PRIVATE glassfuse_component glassfuse_dds_tools glassfuse_sim glassfuse_io glassfuse_security
  CLI11::CLI11)
target_include_directories(bench_link PRIVATE "${PROJECT_SOURCE_DIR}/test")
target_compile_definitions(bench_link PRIVATE GLASSFUSE_CONFIG_DIR="${GLASSFUSE_CONFIG_DIR}")
glassfuse_strict(bench_link)

add_executable(bench_node_path bench_node_path.cpp allocation_counter.cpp)
target_link_libraries(bench_node_path PRIVATE glassfuse_component glassfuse_bench_frames benchmark::benchmark)
target_include_directories(bench_node_path PRIVATE "${PROJECT_SOURCE_DIR}/test")
glassfuse_strict(bench_node_path)

add_executable(bench_occupancy bench_occupancy.cpp)
target_link_libraries(bench_occupancy PRIVATE glassfuse_occupancy glassfuse_bench_frames benchmark::benchmark)
glassfuse_strict(bench_occupancy)

# The Foxglove bridge's image encoding, chosen by this (docs/foxglove.md).
add_executable(bench_foxglove_images bench_foxglove_images.cpp)
target_link_libraries(bench_foxglove_images PRIVATE glassfuse_ros glassfuse_bench_frames opencv_imgcodecs benchmark::benchmark)
glassfuse_strict(bench_foxglove_images)
