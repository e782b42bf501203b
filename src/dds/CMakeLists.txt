# Fast DDS wiring: participants from QoS profiles, typed readers and writers. No algorithm here.
add_library(glassfuse_dds STATIC participant.cpp slow_start_warning.cpp link_faults.cpp counting_udp_transport.cpp)
target_include_directories(glassfuse_dds PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_dds PUBLIC glassfuse_msgs fastrtps fastcdr Threads::Threads)
target_compile_definitions(glassfuse_dds PRIVATE GLASSFUSE_DEFAULT_QOS_FILE="${GLASSFUSE_CONFIG_DIR}/qos.xml")
glassfuse_strict(glassfuse_dds)
