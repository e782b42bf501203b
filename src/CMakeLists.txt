# The algorithm: OpenCV and Eigen only. No DDS, no file I/O, no globals.
add_library(glassfuse_core STATIC
  depth_image.cpp
  sonar_filter.cpp
  roi.cpp
  speckle_detector.cpp
  speckle_scales.cpp
  plane_cut.cpp
  binary_closing.cpp
  outer_contours.cpp
  circularity.cpp
  speckle_incidence.cpp
  speckle_cores.cpp
  cored_speckle.cpp
  speckle_size.cpp
  empty_space.cpp
  tracker.cpp
  run_labels.cpp
  empty_regions.cpp
  reprojection.cpp
  pipeline_parameters.cpp
  parameter_table.cpp
  pipeline.cpp
  sonar_history.cpp
  nearest_name.cpp)
target_include_directories(glassfuse_core PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_core PUBLIC opencv_core opencv_imgproc Eigen3::Eigen)
glassfuse_strict(glassfuse_core)
# The parameter files' fuzzer reaches the parameter table and its validation, not the pipeline.
if(GLASSFUSE_FUZZ)
  set_source_files_properties(parameter_table.cpp pipeline_parameters.cpp PROPERTIES COMPILE_OPTIONS -fsanitize=fuzzer-no-link)
endif()
# The scoring loops are written to vectorise; GCC does so at -O3 (RelWithDebInfo's -O2 is 5x slower
# here: 3.0 ms against 0.64 ms per frame for the disk/ring responses).
target_compile_options(glassfuse_core PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
# The pane's depth rows select z or 0 by three comparisons; under GCC's default -ftrapping-math it
# keeps them as branches (a comparison with NaN may trap), so the row stayed scalar (4.5 % of the
# node's CPU samples). Without trap semantics it vectorises; the arithmetic (no FMA, no
# reassociation) and the bits are the same. Only this file: no other loop of glassfuse_core
# vectorises differently with it.
set_source_files_properties(reprojection.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)

add_subdirectory(map)
add_subdirectory(codec)
add_subdirectory(sim)
add_subdirectory(occupancy)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(tools)
add_subdirectory(dds)
add_subdirectory(security)
add_subdirectory(dds_tools)
add_subdirectory(ros)
add_subdirectory(info)
add_subdirectory(cli)
