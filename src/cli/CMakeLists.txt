add_executable(glassfuse main.cpp demo_command.cpp)
target_link_libraries(glassfuse PRIVATE glassfuse_dds CLI11::CLI11)
glassfuse_strict(glassfuse)
