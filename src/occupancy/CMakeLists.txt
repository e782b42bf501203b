# Occupancy maps (OctoMap) from depth frames and poses, their metric against a scene, and figures.
# No DDS, no file I/O beyond returning OctoMap's bytes.
find_package(octomap REQUIRED)
add_library(glassfuse_occupancy STATIC occupancy_map.cpp map_metric.cpp map_figure.cpp)
target_include_directories(glassfuse_occupancy PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_include_directories(glassfuse_occupancy SYSTEM PUBLIC ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(glassfuse_occupancy PUBLIC glassfuse_core glassfuse_map glassfuse_sim ${OCTOMAP_LIBRARIES})
glassfuse_strict(glassfuse_occupancy)
# Its Impl holds file-local types, which GCC refuses (-Wsubobject-linkage) once batched with others.
set_source_files_properties(map_metric.cpp PROPERTIES SKIP_UNITY_BUILD_INCLUSION ON)
target_compile_options(glassfuse_occupancy PRIVATE $<$<NOT:$<CONFIG:Debug>>:-O3>)
