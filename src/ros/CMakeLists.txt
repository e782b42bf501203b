# ROS interop: bag readers (ROS 1, rosbag2 sqlite3, MCAP), the MCAP writer, ROS 2 message
# conversion and the bag importer. The algorithm library does not link this.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROS_DEPS REQUIRED IMPORTED_TARGET sqlite3 libzstd liblz4)
find_package(BZip2 REQUIRED)
find_package(ZLIB REQUIRED)
# The message layer alone (ROS 2 types <-> the library's and glassfuse's own), for the node's ROS 2
# wire mode without the bag readers' dependencies.
add_library(glassfuse_ros_messages STATIC messages.cpp conversion.cpp glassfuse_messages.cpp ros2_topics.cpp
  fused_join.cpp)
target_include_directories(glassfuse_ros_messages PUBLIC "${PROJECT_SOURCE_DIR}/include")
target_link_libraries(glassfuse_ros_messages PUBLIC glassfuse_core glassfuse_ros2_msgs glassfuse_msgs opencv_imgcodecs)
glassfuse_strict(glassfuse_ros_messages)
glassfuse_fuzz_coverage(glassfuse_ros_messages)
# The ros2msg schema texts alone (no dependencies): for the MCAP writer and the scene channels (src/scene).
add_library(glassfuse_ros2_schemas STATIC ros2_definitions.cpp)
target_include_directories(glassfuse_ros2_schemas PUBLIC "${PROJECT_SOURCE_DIR}/include")
glassfuse_strict(glassfuse_ros2_schemas)
add_library(glassfuse_ros STATIC bag_reader.cpp ros1_bag_reader.cpp rosbag2_sqlite_reader.cpp mcap_reader.cpp chunk_decompress.cpp
  bag_import.cpp mcap_writer.cpp dataset_export.cpp
  transform_messages.cpp transform_tree.cpp)
target_link_libraries(glassfuse_ros PUBLIC glassfuse_io glassfuse_ros_messages glassfuse_ros2_schemas glassfuse_scene PRIVATE PkgConfig::ROS_DEPS BZip2::BZip2 ZLIB::ZLIB Threads::Threads)
glassfuse_strict(glassfuse_ros)
glassfuse_fuzz_coverage(glassfuse_ros)  # the bag readers and the chunk decompressor
