#pragma once
// What the import tests share: the Spot ROS 1 bag's options, and a refusal check.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "glassfuse/ros/bag_import.hpp"
#include "glassfuse/ros/bag_reader.hpp"

namespace glassfuse::test {

constexpr char kSpotDepth[] = "/spot/depth/frontleft/image";

// The real Spot ROS 1 bag (one 424x240 16UC1 frame, no CameraInfo) into DIR/dataset.
inline ros::ImportOptions spot_options(const std::filesystem::path& dir) {
  ros::ImportOptions o;
  o.bag = std::string(GLASSFUSE_TEST_DATA) + "/ros/spot_depth_raw.bag";
  o.out = (dir / "dataset").string();
  o.depth_topic = kSpotDepth;
  o.intrinsics = CameraIntrinsics{212.0, 212.0, 212.0, 120.0};
  return o;
}

// The import fails with a BagError containing `expected`, and leaves no dataset and no staging folder.
inline void expect_refused(const ros::ImportOptions& o, const std::string& expected) {
  try {
    ros::import_bag(o);
    ADD_FAILURE() << "imported; expected the error '" << expected << "'";
  } catch (const ros::BagError& e) {
    EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(o.out)) << "a half-written dataset was left at " << o.out;
  for (const auto& entry : std::filesystem::directory_iterator(std::filesystem::path(o.out).parent_path())) {
    EXPECT_EQ(entry.path().filename().string().find(".import-"), std::string::npos) << entry.path();
  }
}

}  // namespace glassfuse::test
