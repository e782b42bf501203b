# ToF + sonar simulator: ray casting, sensor models, ground truth. Uses only the core's types.
add_library(glassfuse_sim STATIC geometry.cpp speckle.cpp tof_sensor.cpp simulator.cpp)
target_link_libraries(glassfuse_sim PUBLIC glassfuse_core)
glassfuse_strict(glassfuse_sim)
