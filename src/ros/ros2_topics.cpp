#include "glassfuse/ros/ros2_topics.hpp"

#include <cctype>
#include <map>
#include <utility>

namespace glassfuse::ros {

namespace {

// ROS 2's rules for a topic name (design.ros2.org "Topic and Service name mapping"), minus the
// substitutions (~, {node}) glassfuse never needs.
void check_name(const std::string& name, const std::string& what) {
  auto refuse = [&](const std::string& why) { throw TopicNameError(what + " '" + name + "' is not a ROS 2 name: " + why); };
  if (name.empty()) refuse("empty");
  if (name.find("//") != std::string::npos) refuse("'//'");
  if (name.size() > 1 && name.back() == '/') refuse("ends with '/'");
  bool token_start = true;
  for (const char c : name) {
    if (c == '/') {
      token_start = true;
      continue;
    }
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) refuse(std::string("character '") + c + "'");
    if (token_start && std::isdigit(static_cast<unsigned char>(c))) refuse("a token starts with a digit");
    token_start = false;
  }
}

}  // namespace

std::string ros2_dds_topic(const std::string& ros_name, const std::string& node_namespace) {
  check_name(ros_name, "topic");
  if (ros_name.front() == '/') return "rt" + ros_name;
  std::string ns = node_namespace;
  if (!ns.empty() && ns.back() == '/') ns.pop_back();  // "drone1/" is "drone1"
  if (!ns.empty()) {
    check_name(ns, "namespace");
    if (ns.front() != '/') ns = "/" + ns;
  }
  return "rt" + ns + "/" + ros_name;
}

void check_topics(const Ros2Topics& t, const std::string& node_namespace) {
  const std::pair<const char*, const std::string*> named[] = {
      {"depth", &t.depth}, {"camera_info", &t.camera_info}, {"amplitude", &t.amplitude}, {"range", &t.range}, {"pose", &t.pose},
      {"fused", &t.fused}, {"mask", &t.mask},               {"detections", &t.detections}};
  std::map<std::string, const char*> seen;
  for (const auto& [role, name] : named) {
    if (name == &t.amplitude && name->empty()) continue;  // optional: "" switches it off
    const std::string dds = ros2_dds_topic(*name, node_namespace);
    const auto [it, fresh] = seen.emplace(dds, role);
    if (!fresh) {
      throw TopicNameError(std::string("the ") + it->second + " and " + role + " topics are both '" + dds.substr(2) +
                           "': each ROS 2 topic must be its own");
    }
  }
}

}  // namespace glassfuse::ros
