#pragma once
// The ROS 2 message types (idl/ros2, compiled with -typeros2) decoded from a bag's bytes, whether
// the bag is ROS 1 (ROS 1 serialization: the same fields, a seq in the header, little-endian, no
// alignment) or ROS 2 (CDR with its encapsulation header); and encoded as CDR for MCAP and the wire.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "geometry_msgs_PoseStamped.h"
#include "glassfuse/ros/bag_reader.hpp"
#include "sensor_msgs_CameraInfo.h"
#include "sensor_msgs_CompressedImage.h"
#include "sensor_msgs_Image.h"
#include "sensor_msgs_Range.h"

namespace glassfuse::ros {

// A message whose bytes do not decode as its type; the text says what was short or wrong.
class MessageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void decode(const std::vector<uint8_t>& data, Serialization serialization, sensor_msgs::msg::Image& out);
void decode(const std::vector<uint8_t>& data, Serialization serialization, sensor_msgs::msg::CompressedImage& out);
void decode(const std::vector<uint8_t>& data, Serialization serialization, sensor_msgs::msg::CameraInfo& out);
void decode(const std::vector<uint8_t>& data, Serialization serialization, sensor_msgs::msg::Range& out);
void decode(const std::vector<uint8_t>& data, Serialization serialization, geometry_msgs::msg::PoseStamped& out);

// Little-endian CDR with the 4-byte encapsulation header, as rosbag2 and MCAP store ROS 2 messages.
std::vector<uint8_t> encode_cdr(const sensor_msgs::msg::Image& message);
std::vector<uint8_t> encode_cdr(const sensor_msgs::msg::CameraInfo& message);
std::vector<uint8_t> encode_cdr(const sensor_msgs::msg::Range& message);
std::vector<uint8_t> encode_cdr(const geometry_msgs::msg::PoseStamped& message);

int64_t to_nanoseconds(const builtin_interfaces::msg::Time& stamp);
builtin_interfaces::msg::Time to_time(int64_t stamp_ns);

}  // namespace glassfuse::ros
