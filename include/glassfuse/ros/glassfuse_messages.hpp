#pragma once
// glassfuse's own DDS messages (idl/) <-> ROS 2 messages: for MCAP recordings of a live node and for
// the ROS 2 wire mode (docs/ros2.md). The one place that knows both sides of the wire.
#include <cstdint>

#include "DepthFrame.h"
#include "FusedDepth.h"
#include "PoseStamped.h"
#include "Range.h"
#include "glassfuse/depth_image.hpp"
#include "glassfuse/ros/messages.hpp"
#include "glassfuse_msgs_GlassDetections.h"

namespace glassfuse::ros {

// glassfuse -> ROS 2.
sensor_msgs::msg::Image depth_image_of(const msg::DepthFrame& frame);            // bytes copied as they are
sensor_msgs::msg::CameraInfo camera_info_of(const msg::DepthFrame& frame);       // K from fx, fy, cx, cy
sensor_msgs::msg::Range range_of(const msg::Range& range);
geometry_msgs::msg::PoseStamped pose_of(const msg::PoseStamped& pose);
sensor_msgs::msg::Image fused_depth_image_of(const msg::FusedDepth& fused);      // the input's encoding
sensor_msgs::msg::Image glass_mask_image_of(const msg::FusedDepth& fused);       // mono8, 255 = glass
glassfuse_msgs::msg::GlassDetections detections_of(const msg::FusedDepth& fused);
// The same into a kept message, reusing its buffers (the node's and replay's writers, every frame).
void fill_depth_image(const msg::DepthFrame& frame, sensor_msgs::msg::Image& out);
void fill_fused_depth_image(const msg::FusedDepth& fused, sensor_msgs::msg::Image& out);
void fill_glass_mask_image(const msg::FusedDepth& fused, sensor_msgs::msg::Image& out);
void fill_detections(const msg::FusedDepth& fused, glassfuse_msgs::msg::GlassDetections& out);
// The frame's amplitude plane as a sensor_msgs/Image (its encoding, "mono16", and bytes as they
// are, the depth's header); false, `out` untouched, when the frame carries none.
bool fill_amplitude_image(const msg::DepthFrame& frame, sensor_msgs::msg::Image& out);

// ROS 2 -> glassfuse. ROS 2 headers carry no sequence number: the receiver numbers what it got.
// The image's bytes as they are (a big-endian 16UC1 or 32FC1 image is swapped to little-endian);
// intrinsics from K. MessageError if the CameraInfo's size is not the image's or K is uncalibrated.
// Into `out`, so a listener reuses its buffers frame after frame.
void depth_frame_from(const sensor_msgs::msg::Image& image, const sensor_msgs::msg::CameraInfo& info, uint64_t seq,
                      msg::DepthFrame& out);
// With intrinsics already read from a CameraInfo of the image's size (the node reads each once).
void depth_frame_from(const sensor_msgs::msg::Image& image, const CameraIntrinsics& intrinsics, uint64_t seq,
                      msg::DepthFrame& out);
// A sensor_msgs/Image amplitude (mono16 / 16UC1, the IR intensity beside the depth) as the frame's
// amplitude plane; a big-endian image is swapped to little-endian. Its encoding and sizes are
// copied as they are: the node checks them against the depth (message_conversion.hpp).
void attach_amplitude(const sensor_msgs::msg::Image& image, msg::DepthFrame& out);
msg::Range range_from(const sensor_msgs::msg::Range& range, uint64_t seq);
msg::PoseStamped pose_from(const geometry_msgs::msg::PoseStamped& pose, uint64_t seq);
// The three output topics of one frame joined back into the FusedDepth they came from (seq from
// the detections). MessageError if their stamps or sizes disagree or the mask is not mono8.
msg::FusedDepth fused_depth_from(const sensor_msgs::msg::Image& depth, const sensor_msgs::msg::Image& mask,
                                 const glassfuse_msgs::msg::GlassDetections& detections);

}  // namespace glassfuse::ros
