# ROS interop: bag readers (ROS 1, rosbag2 sqlite3, MCAP), the MCAP writer, ROS 2 message
# conversion and the bag importer. The algorithm library does not link this.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ROS_DEPS REQUIRED IMPORTED_TARGET sqlite3 libzstd liblz4)
find_package(BZip2 REQUIRED)
find_package(ZLIB REQUIRED)
add_library(glassfuse_ros STATIC bag_reader.cpp ros1_bag_reader.cpp rosbag2_sqlite_reader.cpp mcap_reader.cpp
  messages.cpp conversion.cpp bag_import.cpp mcap_writer.cpp ros2_definitions.cpp dataset_export.cpp glassfuse_messages.cpp)
target_link_libraries(glassfuse_ros PUBLIC glassfuse_io glassfuse_ros2_msgs glassfuse_msgs PRIVATE PkgConfig::ROS_DEPS BZip2::BZip2 ZLIB::ZLIB)
glassfuse_strict(glassfuse_ros)
