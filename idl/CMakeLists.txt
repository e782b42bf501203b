# IDL -> C++ with fastddsgen 2.3 at build time, into the build tree (never committed).
# -cs: the IDL has members named like their types (Header header), legal in case-sensitive IDL.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(GLASSFUSE_IDL Header DepthFrame Range FusedDepth Diagnostics Parameter PoseStamped GlassMap CompressedFusedDepth OctomapBinary)
set(gen_dir "${CMAKE_CURRENT_BINARY_DIR}/glassfuse/msg")
set(gen_sources)
foreach(name IN LISTS GLASSFUSE_IDL)
  set(outputs "${gen_dir}/${name}.h" "${gen_dir}/${name}.cxx"
              "${gen_dir}/${name}PubSubTypes.h" "${gen_dir}/${name}PubSubTypes.cxx")
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${gen_dir}"
    COMMAND ${FASTDDSGEN} -cs -replace -d "${gen_dir}" -I "${CMAKE_CURRENT_SOURCE_DIR}"
            "${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl" > "${gen_dir}/${name}.log"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl" "${CMAKE_CURRENT_SOURCE_DIR}/Header.idl"
            "${CMAKE_CURRENT_SOURCE_DIR}/PoseStamped.idl"
            "${CMAKE_CURRENT_SOURCE_DIR}/FusedDepth.idl"
    COMMENT "fastddsgen ${name}.idl"
    VERBATIM)
  list(APPEND gen_sources "${gen_dir}/${name}.cxx" "${gen_dir}/${name}PubSubTypes.cxx")
endforeach()

add_library(glassfuse_msgs STATIC ${gen_sources})
# Not batched: with the Make generator a unity batch of generated sources was compiled before
# every fastddsgen run it needs had written its headers ("DepthFrame.h: No such file").
set_target_properties(glassfuse_msgs PROPERTIES UNITY_BUILD OFF)
glassfuse_fuzz_coverage(glassfuse_msgs)  # the message fuzzers' deserialisation
# Generated headers include each other by bare name; users include <glassfuse/msg/X.h>.
target_include_directories(glassfuse_msgs PUBLIC "${CMAKE_CURRENT_BINARY_DIR}" PUBLIC "${gen_dir}")
target_link_libraries(glassfuse_msgs PUBLIC fastrtps fastcdr)

# ROS 2 message types (sensor_msgs, std_msgs, ...) for bags, MCAP and the ROS 2 wire mode.
add_subdirectory(ros2)
