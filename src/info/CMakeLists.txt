# `glassfuse info`: what a bag, dataset or result folder holds (topics, counts, spans, camera, truth).
add_library(glassfuse_info STATIC recording_info.cpp)
target_include_directories(glassfuse_info PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_info PUBLIC glassfuse_ros glassfuse_io)
glassfuse_strict(glassfuse_info)
