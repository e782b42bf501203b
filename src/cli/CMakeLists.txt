add_executable(glassfuse main.cpp parameter_options.cpp simulate_command.cpp process_command.cpp eval_command.cpp demo_command.cpp)
target_link_libraries(glassfuse PRIVATE glassfuse_tools glassfuse_dds CLI11::CLI11)
glassfuse_strict(glassfuse)
target_compile_definitions(glassfuse PRIVATE GLASSFUSE_CONFIG_DIR="${GLASSFUSE_CONFIG_DIR}")
