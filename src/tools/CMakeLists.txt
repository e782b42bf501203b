# Offline jobs over dataset and result folders (simulate, process, eval, figures).
add_library(glassfuse_tools STATIC simulate.cpp process.cpp evaluation.cpp suite.cpp speckle_calibration.cpp
  occupancy_build.cpp figure_annotations.cpp)
target_include_directories(glassfuse_tools PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_tools PUBLIC glassfuse_io glassfuse_sim glassfuse_map glassfuse_occupancy glassfuse_core)
glassfuse_strict(glassfuse_tools)
