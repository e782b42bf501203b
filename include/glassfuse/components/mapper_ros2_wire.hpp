#pragma once
// The mapper's ROS 2 wire (`glassfuse mapper --ros2`, docs/mapping.md "On the ROS 2 wire"): the pose
// from geometry_msgs/PoseStamped on a ROS 2 topic (as the node reads it with --ros2), and the octree
// also as octomap_msgs/msg/Octomap on a ROS 2 topic, the type rviz2's octomap plugin and
// octomap_msgs::msgToMap read. The FusedDepth stays glassfuse's: the node writes it with --ros2 too.
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "OctomapBinary.h"
#include "PoseStamped.h"

namespace glassfuse {

namespace dds {
class Participant;
}

struct MapperRos2Topics {
  std::string pose = "/tof/pose";             // geometry_msgs/PoseStamped: the camera in the world
  std::string octomap = "/glassfuse/octomap"; // octomap_msgs/Octomap (binary)
};

// ros::TopicNameError for a name ROS 2 would refuse, or for the two names resolving to one topic.
void check_mapper_ros2_topics(const MapperRos2Topics& topics, const std::string& node_namespace);

class MapperRos2Wire {
 public:
  // The pose reader is best effort (SensorDataQoS publishers and reliable ones both match); the
  // Octomap writer has the octomap_writer profile (reliable, transient local, keep last 1: a late
  // rviz2 gets the last map), asynchronous as glassfuse's own. Throws dds::DdsError or ros::TopicNameError.
  MapperRos2Wire(dds::Participant& participant, const MapperRos2Topics& topics, const std::string& node_namespace,
                 std::function<void(const msg::PoseStamped&)> on_pose);
  ~MapperRos2Wire();  // no callback runs after this
  void stop_reading();  // no pose callback after this; write() still works (idempotent)
  MapperRos2Wire(const MapperRos2Wire&) = delete;
  MapperRos2Wire& operator=(const MapperRos2Wire&) = delete;

  // The same octree as octomap_msgs/Octomap (header without seq, which ROS 2 has not); false if refused.
  bool write(const msg::OctomapBinary& octree);
  int octomap_readers() const;
  bool wait_for_readers(int count, std::chrono::milliseconds timeout) const;
  bool wait_for_pose_writers(int count, std::chrono::milliseconds timeout) const;
  unsigned long long pose_lost() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse
