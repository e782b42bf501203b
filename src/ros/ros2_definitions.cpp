#include "glassfuse/ros/ros2_definitions.hpp"

#include <map>
#include <stdexcept>

namespace glassfuse::ros {

namespace {

struct Definition {
  const char* text;
  std::vector<std::string> uses;  // every type it depends on, nearest first
};

const std::map<std::string, Definition>& definitions() {
  static const std::map<std::string, Definition> table = {
      {"builtin_interfaces/msg/Time", {"int32 sec\nuint32 nanosec\n", {}}},
      {"std_msgs/msg/Header", {"builtin_interfaces/Time stamp\nstring frame_id\n", {"builtin_interfaces/msg/Time"}}},
      {"sensor_msgs/msg/Image",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring encoding\nuint8 is_bigendian\nuint32 step\nuint8[] data\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time"}}},
      {"sensor_msgs/msg/CompressedImage",
       {"std_msgs/Header header\nstring format\nuint8[] data\n", {"std_msgs/msg/Header", "builtin_interfaces/msg/Time"}}},
      {"sensor_msgs/msg/RegionOfInterest",
       {"uint32 x_offset\nuint32 y_offset\nuint32 height\nuint32 width\nbool do_rectify\n", {}}},
      {"sensor_msgs/msg/CameraInfo",
       {"std_msgs/Header header\nuint32 height\nuint32 width\nstring distortion_model\nfloat64[] d\nfloat64[9] k\n"
        "float64[9] r\nfloat64[12] p\nuint32 binning_x\nuint32 binning_y\nRegionOfInterest roi\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "sensor_msgs/msg/RegionOfInterest"}}},
      {"sensor_msgs/msg/Range",
       {"uint8 ULTRASOUND=0\nuint8 INFRARED=1\nstd_msgs/Header header\nuint8 radiation_type\nfloat32 field_of_view\n"
        "float32 min_range\nfloat32 max_range\nfloat32 range\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time"}}},
      {"geometry_msgs/msg/Point", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Quaternion", {"float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n", {}}},
      {"geometry_msgs/msg/Pose",
       {"Point position\nQuaternion orientation\n", {"geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/PoseStamped",
       {"std_msgs/Header header\nPose pose\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "geometry_msgs/msg/Pose", "geometry_msgs/msg/Point",
         "geometry_msgs/msg/Quaternion"}}},
  };
  return table;
}

// "sensor_msgs/msg/Image" -> "sensor_msgs/Image", the spelling of the MSG: separator lines.
std::string short_name(const std::string& type) {
  const size_t a = type.find("/msg/");
  return a == std::string::npos ? type : type.substr(0, a) + "/" + type.substr(a + 5);
}

}  // namespace

std::string ros2msg_definition(const std::string& type) {
  const auto it = definitions().find(type);
  if (it == definitions().end()) throw std::invalid_argument("no ros2msg definition for '" + type + "'");
  std::string text = it->second.text;
  for (const auto& dependency : it->second.uses) {
    text += std::string(80, '=') + "\nMSG: " + short_name(dependency) + "\n" + definitions().at(dependency).text;
  }
  return text;
}

std::vector<std::string> ros2msg_types() {
  std::vector<std::string> out;
  for (const auto& [name, d] : definitions()) out.push_back(name);
  return out;
}

}  // namespace glassfuse::ros
