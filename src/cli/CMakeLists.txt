add_executable(glassfuse main.cpp parameter_options.cpp dds_options.cpp simulate_command.cpp process_command.cpp
  eval_command.cpp node_command.cpp replay_command.cpp echo_command.cpp record_command.cpp param_command.cpp
  demo_command.cpp calibrate_command.cpp import_command.cpp export_command.cpp map_command.cpp
  mapper_command.cpp ros2_options.cpp shm_clean_command.cpp security_command.cpp)
target_link_libraries(glassfuse PRIVATE glassfuse_tools glassfuse_dds_tools glassfuse_component glassfuse_ros glassfuse_security CLI11::CLI11)
glassfuse_strict(glassfuse)
target_compile_definitions(glassfuse PRIVATE GLASSFUSE_CONFIG_DIR="${GLASSFUSE_CONFIG_DIR}")
