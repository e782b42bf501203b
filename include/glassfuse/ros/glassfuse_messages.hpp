#pragma once
// glassfuse's own DDS messages (idl/) -> ROS 2 messages, for MCAP recordings of a live node.
#include "DepthFrame.h"
#include "FusedDepth.h"
#include "Range.h"
#include "glassfuse/ros/messages.hpp"

namespace glassfuse::ros {

sensor_msgs::msg::Image depth_image_of(const msg::DepthFrame& frame);            // bytes copied as they are
sensor_msgs::msg::CameraInfo camera_info_of(const msg::DepthFrame& frame);       // K from fx, fy, cx, cy
sensor_msgs::msg::Range range_of(const msg::Range& range);
sensor_msgs::msg::Image fused_depth_image_of(const msg::FusedDepth& fused);      // the input's encoding
sensor_msgs::msg::Image glass_mask_image_of(const msg::FusedDepth& fused);       // mono8, 255 = glass

}  // namespace glassfuse::ros
