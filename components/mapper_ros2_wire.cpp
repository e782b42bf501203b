#include "glassfuse/components/mapper_ros2_wire.hpp"

#include <algorithm>
#include <mutex>

#include "geometry_msgs_PoseStampedPubSubTypes.h"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/ros/glassfuse_messages.hpp"
#include "glassfuse/ros/ros2_topics.hpp"
#include "octomap_msgs_OctomapPubSubTypes.h"

namespace glassfuse {

namespace {

using MapperRos2PoseReader = dds::Reader<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>;
using MapperRos2OctomapWriter = dds::Writer<octomap_msgs::msg::Octomap, octomap_msgs::msg::OctomapPubSubType>;

// Asynchronous, as the OctomapBinary writer: a map of megabytes goes out on Fast DDS's thread.
std::unique_ptr<MapperRos2OctomapWriter> make_ros2_octomap_writer(dds::Participant& participant,
                                                                   const std::string& topic) {
  auto qos = participant.writer_qos("octomap_writer");
  qos.publish_mode().kind = eprosima::fastdds::dds::ASYNCHRONOUS_PUBLISH_MODE;
  return std::make_unique<MapperRos2OctomapWriter>(participant, topic, qos, "profile 'octomap_writer'");
}

}  // namespace

void check_mapper_ros2_topics(const MapperRos2Topics& topics, const std::string& node_namespace) {
  const std::string pose = ros::ros2_dds_topic(topics.pose, node_namespace);
  const std::string octomap = ros::ros2_dds_topic(topics.octomap, node_namespace);
  if (pose == octomap) {
    throw ros::TopicNameError("the pose and octomap topics are both '" + pose.substr(2) +
                              "': each ROS 2 topic must be its own");
  }
}

struct MapperRos2Wire::Impl {
  Impl(dds::Participant& participant, const MapperRos2Topics& topics, const std::string& ns,
       std::function<void(const msg::PoseStamped&)> pose_callback)
      : on_pose(std::move(pose_callback)) {
    check_mapper_ros2_topics(topics, ns);
    octomap = make_ros2_octomap_writer(participant, ros::ros2_dds_topic(topics.octomap, ns));
    pose = std::make_unique<MapperRos2PoseReader>(participant, ros::ros2_dds_topic(topics.pose, ns),
                                                  "ros2_sensor_reader", [this](geometry_msgs::msg::PoseStamped&& p) {
                                                    on_pose(ros::pose_from(p, ++pose_seq));
                                                  });
  }

  std::function<void(const msg::PoseStamped&)> on_pose;
  uint64_t pose_seq = 0;  // listener thread only: ROS 2 headers carry none
  std::unique_ptr<MapperRos2OctomapWriter> octomap;
  mutable std::mutex pose_mutex;  // stop_reading() against the worker's diagnostics
  std::unique_ptr<MapperRos2PoseReader> pose;
  octomap_msgs::msg::Octomap message;  // the mapper's worker only: its data buffer is reused
};

MapperRos2Wire::MapperRos2Wire(dds::Participant& participant, const MapperRos2Topics& topics,
                               const std::string& node_namespace, std::function<void(const msg::PoseStamped&)> on_pose)
    : impl_(std::make_unique<Impl>(participant, topics, node_namespace, std::move(on_pose))) {}

MapperRos2Wire::~MapperRos2Wire() { stop_reading(); }

void MapperRos2Wire::stop_reading() {
  std::lock_guard<std::mutex> lock(impl_->pose_mutex);
  impl_->pose.reset();
}

bool MapperRos2Wire::write(const msg::OctomapBinary& octree) {
  octomap_msgs::msg::Octomap& m = impl_->message;
  m.header().stamp().sec(octree.header().stamp().sec());
  m.header().stamp().nanosec(octree.header().stamp().nanosec());
  m.header().frame_id(octree.header().frame_id());
  m.binary(octree.binary());
  m.id(octree.id());
  m.resolution(octree.resolution());
  // int8 on the wire (ROS 2's int8[]), the same bytes as OctomapBinary's octets.
  m.data().resize(octree.data().size());
  std::copy(octree.data().begin(), octree.data().end(), reinterpret_cast<uint8_t*>(m.data().data()));
  return impl_->octomap->write(m);
}

int MapperRos2Wire::octomap_readers() const { return impl_->octomap->matched(); }

bool MapperRos2Wire::wait_for_readers(int count, std::chrono::milliseconds timeout) const {
  return impl_->octomap->wait_for_readers(count, timeout);
}

bool MapperRos2Wire::wait_for_pose_writers(int count, std::chrono::milliseconds timeout) const {
  std::lock_guard<std::mutex> lock(impl_->pose_mutex);
  return impl_->pose && impl_->pose->wait_for_writers(count, timeout);
}

unsigned long long MapperRos2Wire::pose_lost() const {
  std::lock_guard<std::mutex> lock(impl_->pose_mutex);
  return impl_->pose ? impl_->pose->lost() : 0;
}

}  // namespace glassfuse
