add_executable(glassfuse main.cpp parameter_options.cpp dds_options.cpp simulate_command.cpp process_command.cpp
  eval_command.cpp node_command.cpp replay_command.cpp echo_command.cpp record_command.cpp param_command.cpp
  demo_command.cpp calibrate_command.cpp import_command.cpp export_command.cpp map_command.cpp
  mapper_command.cpp ros2_options.cpp shm_clean_command.cpp security_command.cpp info_command.cpp version.cpp
  usage_check.cpp foxglove_command.cpp)
target_link_libraries(glassfuse PRIVATE glassfuse_tools glassfuse_dds_tools glassfuse_component glassfuse_ros glassfuse_security
  glassfuse_info CLI11::CLI11)
glassfuse_strict(glassfuse)
target_compile_definitions(glassfuse PRIVATE GLASSFUSE_CONFIG_DIR="${GLASSFUSE_CONFIG_DIR}")
# --version: `git describe` rewritten at every build when it changed (src/cli/git_describe.cmake).
add_custom_target(glassfuse_git_describe
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/glassfuse_git_describe.hpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/git_describe.cmake
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/glassfuse_git_describe.hpp
  COMMENT "git describe for glassfuse --version")
add_dependencies(glassfuse glassfuse_git_describe)
target_include_directories(glassfuse PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
target_compile_definitions(glassfuse PRIVATE GLASSFUSE_VERSION="${PROJECT_VERSION}")
