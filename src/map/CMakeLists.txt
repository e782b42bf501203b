# The pane map: poses, world-frame panes, and the stage that fills them into frames. No DDS, no I/O.
add_library(glassfuse_map STATIC camera_pose.cpp camera_motion.cpp pane_map.cpp map_stage.cpp wall_openings.cpp)
target_include_directories(glassfuse_map PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_map PUBLIC glassfuse_core)
glassfuse_strict(glassfuse_map)
target_compile_options(glassfuse_map PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
