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
      // The scene channels (src/scene), as ROS 2 Humble defines them.
      {"builtin_interfaces/msg/Duration", {"int32 sec\nuint32 nanosec\n", {}}},
      {"geometry_msgs/msg/Vector3", {"float64 x\nfloat64 y\nfloat64 z\n", {}}},
      {"geometry_msgs/msg/Transform",
       {"Vector3 translation\nQuaternion rotation\n", {"geometry_msgs/msg/Vector3", "geometry_msgs/msg/Quaternion"}}},
      {"geometry_msgs/msg/TransformStamped",
       {"std_msgs/Header header\nstring child_frame_id\nTransform transform\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "geometry_msgs/msg/Transform", "geometry_msgs/msg/Vector3",
         "geometry_msgs/msg/Quaternion"}}},
      {"tf2_msgs/msg/TFMessage",
       {"geometry_msgs/TransformStamped[] transforms\n",
        {"geometry_msgs/msg/TransformStamped", "std_msgs/msg/Header", "builtin_interfaces/msg/Time",
         "geometry_msgs/msg/Transform", "geometry_msgs/msg/Vector3", "geometry_msgs/msg/Quaternion"}}},
      {"std_msgs/msg/ColorRGBA", {"float32 r\nfloat32 g\nfloat32 b\nfloat32 a\n", {}}},
      {"visualization_msgs/msg/UVCoordinate", {"float32 u\nfloat32 v\n", {}}},
      {"visualization_msgs/msg/MeshFile", {"string filename\nuint8[] data\n", {}}},
      {"visualization_msgs/msg/Marker",
       {"int32 ARROW=0\nint32 CUBE=1\nint32 SPHERE=2\nint32 CYLINDER=3\nint32 LINE_STRIP=4\nint32 LINE_LIST=5\n"
        "int32 CUBE_LIST=6\nint32 SPHERE_LIST=7\nint32 POINTS=8\nint32 TEXT_VIEW_FACING=9\nint32 MESH_RESOURCE=10\n"
        "int32 TRIANGLE_LIST=11\nint32 ADD=0\nint32 MODIFY=0\nint32 DELETE=2\nint32 DELETEALL=3\n"
        "std_msgs/Header header\nstring ns\nint32 id\nint32 type\nint32 action\ngeometry_msgs/Pose pose\n"
        "geometry_msgs/Vector3 scale\nstd_msgs/ColorRGBA color\nbuiltin_interfaces/Duration lifetime\nbool frame_locked\n"
        "geometry_msgs/Point[] points\nstd_msgs/ColorRGBA[] colors\nstring texture_resource\n"
        "sensor_msgs/CompressedImage texture\nUVCoordinate[] uv_coordinates\nstring text\nstring mesh_resource\n"
        "MeshFile mesh_file\nbool mesh_use_embedded_materials\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "geometry_msgs/msg/Pose", "geometry_msgs/msg/Point",
         "geometry_msgs/msg/Quaternion", "geometry_msgs/msg/Vector3", "std_msgs/msg/ColorRGBA",
         "builtin_interfaces/msg/Duration", "sensor_msgs/msg/CompressedImage", "visualization_msgs/msg/UVCoordinate",
         "visualization_msgs/msg/MeshFile"}}},
      {"visualization_msgs/msg/MarkerArray",
       {"Marker[] markers\n",
        {"visualization_msgs/msg/Marker", "std_msgs/msg/Header", "builtin_interfaces/msg/Time", "geometry_msgs/msg/Pose",
         "geometry_msgs/msg/Point", "geometry_msgs/msg/Quaternion", "geometry_msgs/msg/Vector3", "std_msgs/msg/ColorRGBA",
         "builtin_interfaces/msg/Duration", "sensor_msgs/msg/CompressedImage", "visualization_msgs/msg/UVCoordinate",
         "visualization_msgs/msg/MeshFile"}}},
      {"diagnostic_msgs/msg/KeyValue", {"string key\nstring value\n", {}}},
      {"diagnostic_msgs/msg/DiagnosticStatus",
       {"byte OK=0\nbyte WARN=1\nbyte ERROR=2\nbyte STALE=3\nbyte level\nstring name\nstring message\n"
        "string hardware_id\nKeyValue[] values\n",
        {"diagnostic_msgs/msg/KeyValue"}}},
      {"diagnostic_msgs/msg/DiagnosticArray",
       {"std_msgs/Header header\nDiagnosticStatus[] status\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "diagnostic_msgs/msg/DiagnosticStatus",
         "diagnostic_msgs/msg/KeyValue"}}},
      {"octomap_msgs/msg/Octomap",
       {"std_msgs/Header header\nbool binary\nstring id\nfloat64 resolution\nint8[] data\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time"}}},
      // ros2/glassfuse_msgs/msg/*.msg without the comments (test_scene checks the fields agree).
      {"glassfuse_msgs/msg/GlassDetection",
       {"uint8 SOURCE_SPECKLE=0\nuint8 SOURCE_MAP=1\nfloat32 u\nfloat32 v\nfloat32 depth\nfloat32[3] normal\n"
        "float32 plane_offset\nuint32 track_id\nuint32 hits\nsensor_msgs/RegionOfInterest region\nuint32 filled_pixels\n"
        "float32 circularity\nfloat32 empty_ratio\nuint8 source\n",
        {"sensor_msgs/msg/RegionOfInterest"}}},
      {"glassfuse_msgs/msg/GlassDetections",
       {"std_msgs/Header header\nuint64 seq\nbool sonar_used\nfloat32 sonar_range\nuint32 processing_us\n"
        "GlassDetection[] detections\n",
        {"std_msgs/msg/Header", "builtin_interfaces/msg/Time", "glassfuse_msgs/msg/GlassDetection",
         "sensor_msgs/msg/RegionOfInterest"}}},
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
