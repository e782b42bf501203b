#include "glassfuse/dds_tools/sensor_outlet.hpp"

#include "DepthFramePubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "geometry_msgs_PoseStampedPubSubTypes.h"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/ros/glassfuse_messages.hpp"
#include "sensor_msgs_CameraInfoPubSubTypes.h"
#include "sensor_msgs_ImagePubSubTypes.h"
#include "sensor_msgs_RangePubSubTypes.h"

namespace glassfuse::dds_tools {

namespace {

template <class Message, class PubSubType>
using WriterPtr = std::unique_ptr<dds::Writer<Message, PubSubType>>;

class NativeOutlet : public SensorOutlet {
 public:
  NativeOutlet(dds::Participant& participant, const SensorTopics& t, bool poses)
      : depth_(participant, t.depth, "depth_writer"), range_(participant, t.range, "range_writer") {
    if (poses) pose_ = std::make_unique<dds::Writer<msg::PoseStamped, msg::PoseStampedPubSubType>>(participant, t.pose, "pose_writer");
  }
  bool wait_for_readers(std::chrono::milliseconds timeout) const override { return depth_.wait_for_readers(1, timeout); }
  bool write_frame(const msg::DepthFrame& frame) override { return depth_.write(frame); }
  bool write_range(const msg::Range& range) override { return range_.write(range); }
  bool write_pose(const msg::PoseStamped& pose) override { return pose_ && pose_->write(pose); }

 private:
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth_;
  dds::Writer<msg::Range, msg::RangePubSubType> range_;
  WriterPtr<msg::PoseStamped, msg::PoseStampedPubSubType> pose_;
};

// As a ROS 2 camera driver and sonar publish: sensor-data QoS.
class Ros2Outlet : public SensorOutlet {
 public:
  Ros2Outlet(dds::Participant& participant, const SensorTopics& t, bool poses)
      : depth_(participant, ros::ros2_dds_topic(t.ros2->depth, t.node_namespace), "ros2_sensor_writer"),
        info_(participant, ros::ros2_dds_topic(t.ros2->camera_info, t.node_namespace), "ros2_sensor_writer"),
        range_(participant, ros::ros2_dds_topic(t.ros2->range, t.node_namespace), "ros2_sensor_writer") {
    if (poses) {
      pose_ = std::make_unique<dds::Writer<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType>>(
          participant, ros::ros2_dds_topic(t.ros2->pose, t.node_namespace), "ros2_sensor_writer");
    }
    if (!t.ros2->amplitude.empty()) {
      amplitude_ = std::make_unique<dds::Writer<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType>>(
          participant, ros::ros2_dds_topic(t.ros2->amplitude, t.node_namespace), "ros2_sensor_writer");
    }
  }
  bool wait_for_readers(std::chrono::milliseconds timeout) const override {
    return depth_.wait_for_readers(1, timeout) && info_.wait_for_readers(1, timeout);
  }
  bool write_frame(const msg::DepthFrame& frame) override {
    // The intrinsics first: a subscriber makes a frame of an image only once it knows them.
    const bool info_ok = info_.write(ros::camera_info_of(frame));
    // The amplitude before its depth, as a driver may: the node pairs them by stamp either way,
    // and this way the depth never waits.
    bool amplitude_ok = true;
    if (amplitude_ && ros::fill_amplitude_image(frame, amplitude_image_)) amplitude_ok = amplitude_->write(amplitude_image_);
    ros::fill_depth_image(frame, image_);
    return depth_.write(image_) && info_ok && amplitude_ok;
  }
  bool write_range(const msg::Range& range) override { return range_.write(ros::range_of(range)); }
  bool write_pose(const msg::PoseStamped& pose) override { return pose_ && pose_->write(ros::pose_of(pose)); }

 private:
  dds::Writer<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType> depth_;
  dds::Writer<sensor_msgs::msg::CameraInfo, sensor_msgs::msg::CameraInfoPubSubType> info_;
  dds::Writer<sensor_msgs::msg::Range, sensor_msgs::msg::RangePubSubType> range_;
  WriterPtr<geometry_msgs::msg::PoseStamped, geometry_msgs::msg::PoseStampedPubSubType> pose_;
  WriterPtr<sensor_msgs::msg::Image, sensor_msgs::msg::ImagePubSubType> amplitude_;  // with an amplitude topic
  sensor_msgs::msg::Image image_, amplitude_image_;  // kept: their pixel buffers are reused frame after frame
};

}  // namespace

std::unique_ptr<SensorOutlet> make_sensor_outlet(dds::Participant& participant, const SensorTopics& topics, bool poses) {
  if (topics.ros2) return std::make_unique<Ros2Outlet>(participant, topics, poses);
  return std::make_unique<NativeOutlet>(participant, topics, poses);
}

}  // namespace glassfuse::dds_tools
