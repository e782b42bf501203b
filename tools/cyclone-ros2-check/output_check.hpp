#pragma once
// What the check expects back from glassfuse's ROS 2 outputs for each frame it sent, and what came:
// fused depth (sensor_msgs/Image 16UC1), glass mask (sensor_msgs/Image mono8), detections
// (glassfuse_msgs/GlassDetections), each stamped as the input frame it answers.
#include <chrono>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "glassfuse_msgs/msg/GlassDetections_.h"
#include "sensor_msgs/msg/Image_.h"
#include "synthetic_pane.hpp"

namespace cyclone_check {

struct FrameOutcome {
  int index = 0;
  int32_t sec = 0;
  uint32_t nanosec = 0;
  bool fused = false, mask = false, detections = false;  // arrived with the right stamp and format
  // The mask and the fused depth, once both are in.
  uint64_t mask_in_pane = 0, mask_outside_pane = 0;
  uint64_t filled_off_pane_depth = 0;  // masked pixels whose fused depth is off the pane's by > tolerance
  uint64_t changed_unmasked = 0;       // unmasked pixels whose fused depth differs from the input
  bool images_compared = false;
  // The detections.
  uint64_t seq = 0;
  uint32_t panes = 0;
  float pane_depth_m = 0.f;
  bool region_is_pane = false;
  std::chrono::steady_clock::time_point sent_at, complete_at;  // image written; its last output in
};

struct CheckSummary {
  int sent = 0;
  int fused = 0, mask = 0, detections = 0;  // frames with that output, right stamp and format
  int complete = 0;                          // frames with all three
  int unknown_stamps = 0, duplicates = 0, bad_format = 0;
  int seq_breaks = 0;       // frames whose seq - index differs from the first frame's
  int64_t seq_offset = 0;   // seq - frame index (0 for a node that saw no frame before)
  int glass_expected = 0;   // frames from expect_glass_from on
  int glass_found = 0;      // of those: a pane detected at the pane's depth, mask covering the pane
  uint64_t min_mask_in_pane = 0, max_mask_outside = 0, max_filled_off_depth = 0, max_changed_unmasked = 0;
  double latency_p50_ms = 0, latency_max_ms = 0;  // image written -> its last output taken
  std::vector<std::string> errors;  // the first few, for the log
  bool passed() const;
};

class OutputCheck {
 public:
  explicit OutputCheck(const Scene& scene) : scene_(scene), input_(scene.depth_16uc1()) {}

  void sent(int index, int32_t sec, uint32_t nanosec);
  void on_fused(const sensor_msgs_msg_dds__Image_& image);
  void on_mask(const sensor_msgs_msg_dds__Image_& image);
  void on_detections(const glassfuse_msgs_msg_dds__GlassDetections_& message);

  // True once every sent frame has all three outputs; once the frame of this stamp has.
  bool all_back() const;
  bool back(int32_t sec, uint32_t nanosec) const;
  CheckSummary summary(int expect_glass_from) const;
  const std::map<int64_t, FrameOutcome>& frames() const { return frames_; }

  static constexpr uint16_t kFillToleranceMm = 20;
  static constexpr double kMinPaneCoverage = 0.9;  // of the pane's pixels masked as glass

 private:
  FrameOutcome* frame_for(const std_msgs_msg_dds__Header_& header, const char* topic);
  bool image_format(const sensor_msgs_msg_dds__Image_& image, const char* topic, const char* encoding,
                    uint32_t bytes_per_pixel);
  void compare_images(FrameOutcome& frame);
  void error(std::string text);
  void note_complete(FrameOutcome& frame);

  Scene scene_;
  std::vector<uint8_t> input_;
  std::map<int64_t, FrameOutcome> frames_;  // by stamp, ns
  std::map<int64_t, std::vector<uint8_t>> fused_bytes_, mask_bytes_;  // until the other image is in
  int unknown_stamps_ = 0, duplicates_ = 0, bad_format_ = 0;
  std::vector<std::string> errors_;
};

}  // namespace cyclone_check
