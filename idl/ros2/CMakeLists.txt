# ROS 2 message types, laid out as ROS 2 defines them, compiled with fastddsgen -typeros2 so their
# DDS type names are ROS 2's (sensor_msgs::msg::dds_::Image_): the same types decode bags and, on the
# wire, talk to ROS 2 nodes. File names carry the package (std_msgs_Header) so the generated headers
# never collide with glassfuse's own (Header.h).
set(GLASSFUSE_ROS2_IDL builtin_interfaces_Time std_msgs_Header sensor_msgs_Image sensor_msgs_CompressedImage
    glassfuse_msgs_GlassDetection glassfuse_msgs_GlassDetections
    sensor_msgs_CameraInfo sensor_msgs_Range geometry_msgs_PoseStamped octomap_msgs_Octomap)
set(ros2_dir "${CMAKE_CURRENT_SOURCE_DIR}")
set(ros2_gen "${CMAKE_CURRENT_BINARY_DIR}/glassfuse/ros2_msg")
set(ros2_idl_files)
foreach(name IN LISTS GLASSFUSE_ROS2_IDL)
  list(APPEND ros2_idl_files "${ros2_dir}/${name}.idl")
endforeach()
set(ros2_sources)
foreach(name IN LISTS GLASSFUSE_ROS2_IDL)
  set(outputs "${ros2_gen}/${name}.h" "${ros2_gen}/${name}.cxx"
              "${ros2_gen}/${name}PubSubTypes.h" "${ros2_gen}/${name}PubSubTypes.cxx")
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory "${ros2_gen}"
    COMMAND ${FASTDDSGEN} -cs -typeros2 -replace -d "${ros2_gen}" -I "${ros2_dir}" "${ros2_dir}/${name}.idl"
            > "${ros2_gen}/${name}.log"
    DEPENDS ${ros2_idl_files}
    COMMENT "fastddsgen -typeros2 ${name}.idl"
    VERBATIM)
  list(APPEND ros2_sources "${ros2_gen}/${name}.cxx" "${ros2_gen}/${name}PubSubTypes.cxx")
endforeach()

add_library(glassfuse_ros2_msgs STATIC ${ros2_sources})
set_target_properties(glassfuse_ros2_msgs PROPERTIES UNITY_BUILD OFF)  # as glassfuse_msgs (../CMakeLists.txt)
target_include_directories(glassfuse_ros2_msgs PUBLIC "${CMAKE_CURRENT_BINARY_DIR}" PUBLIC "${ros2_gen}")
target_link_libraries(glassfuse_ros2_msgs PUBLIC fastrtps fastcdr)
