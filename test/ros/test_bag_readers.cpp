// The three bag readers on real recordings made by ROS's own tools (test/data/ros/README.md).
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>

#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/messages.hpp"
#include "ros_test_data.hpp"

namespace glassfuse::ros {
namespace {

using test::ros_data;

std::map<std::string, std::string> topic_types(BagReader& bag) {
  std::map<std::string, std::string> out;
  for (const auto& t : bag.topics()) out[t.name] = t.type;
  return out;
}

TEST(Ros1Bag, ReadsTheSpotDepthFrameAs16UC1Millimetres) {
  auto bag = open_bag(ros_data("spot_depth_raw.bag"));
  EXPECT_EQ(bag->format(), "ROS 1 bag");
  const auto types = topic_types(*bag);
  ASSERT_EQ(types.size(), 4u);
  EXPECT_EQ(types.at("/spot/depth/frontleft/image"), "sensor_msgs/msg/Image");
  BagMessage m;
  int depth_messages = 0, all = 0;
  while (bag->next(m)) {
    ++all;
    if (m.topic->name != "/spot/depth/frontleft/image") continue;
    ++depth_messages;
    EXPECT_EQ(m.topic->serialization, Serialization::ros1);
    sensor_msgs::msg::Image image;
    decode(m.data, m.topic->serialization, image);
    EXPECT_EQ(image.encoding(), "16UC1");
    DepthConversionStats stats;
    const cv::Mat mm = depth_to_millimetres(image, stats);
    ASSERT_EQ(mm.cols, 424);
    ASSERT_EQ(mm.rows, 240);
    double lo = 0, hi = 0;
    cv::minMaxLoc(mm, &lo, &hi, nullptr, nullptr, mm > 0);
    // The README's facts, measured independently when the file was added.
    EXPECT_EQ(cv::countNonZero(mm), 65429);
    EXPECT_EQ(lo, 485);
    EXPECT_EQ(hi, 4820);
    EXPECT_GT(to_nanoseconds(image.header().stamp()), 1600000000LL * 1000000000LL);
    EXPECT_GT(m.log_time_ns, 0);
  }
  EXPECT_EQ(depth_messages, 1);
  EXPECT_EQ(all, 4);
  EXPECT_DOUBLE_EQ(bag->progress(), 1.0);
}

TEST(Ros1Bag, CompressedDepthDecodesToTheSameFrameAsTheRawBag) {
  const auto first_on = [](const std::string& file, const std::string& topic, BagMessage& m) {
    auto bag = open_bag(ros_data(file));
    while (bag->next(m)) {
      if (m.topic->name == topic) return std::string(m.topic->type);
    }
    return std::string();
  };
  BagMessage raw, compressed;
  ASSERT_EQ(first_on("spot_depth_raw.bag", "/spot/depth/frontleft/image", raw), "sensor_msgs/msg/Image");
  ASSERT_EQ(first_on("spot_compressed_depth.bag", "/spot/depth/frontleft/image/compressedDepth", compressed),
            "sensor_msgs/msg/CompressedImage");
  sensor_msgs::msg::Image image;
  decode(raw.data, Serialization::ros1, image);
  sensor_msgs::msg::CompressedImage packed;
  decode(compressed.data, Serialization::ros1, packed);
  EXPECT_NE(packed.format().find("compressedDepth"), std::string::npos);
  DepthConversionStats stats;
  const cv::Mat a = depth_to_millimetres(image, stats);
  const cv::Mat b = compressed_depth_to_millimetres(packed);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(cv::countNonZero(a != b), 0);  // PNG is lossless
}

TEST(Rosbag2Sqlite, ReadsEveryRangeMessageOfTheWebotsBag) {
  auto bag = open_bag(ros_data("webots_range_0.db3"));
  EXPECT_EQ(bag->format(), "rosbag2 sqlite3");
  const auto types = topic_types(*bag);
  EXPECT_EQ(types.at("/tof"), "sensor_msgs/msg/Range");
  EXPECT_EQ(types.at("/scan"), "sensor_msgs/msg/LaserScan");
  uint64_t listed_tof = 0;
  for (const auto& t : bag->topics()) {
    if (t.name == "/tof") listed_tof = t.message_count;
  }
  EXPECT_EQ(listed_tof, 809u);
  BagMessage m;
  int tof = 0, finite = 0;
  int64_t previous = 0;
  while (bag->next(m)) {
    EXPECT_GE(m.log_time_ns, previous);  // timestamp order
    previous = m.log_time_ns;
    if (m.topic->name != "/tof") continue;
    EXPECT_EQ(m.data.size(), 40u);
    sensor_msgs::msg::Range r;
    decode(m.data, m.topic->serialization, r);
    // Header stamps are Webots' simulation clock (seconds since start), the bag time is wall clock.
    EXPECT_LT(to_nanoseconds(r.header().stamp()), 100LL * 1000000000LL);
    EXPECT_GT(m.log_time_ns, 1600000000LL * 1000000000LL);
    EXPECT_LT(r.min_range(), r.max_range());
    if (std::isfinite(r.range())) {
      ++finite;
      EXPECT_GE(r.range(), 0.0f);
      EXPECT_LE(r.range(), r.max_range() + 1e-3f);
    }
    ++tof;
  }
  EXPECT_EQ(tof, 809);
  EXPECT_GT(finite, 0);
}

// Runs `sql` on a copy of the Webots bag; the copy's path.
std::string edited_webots_bag(const std::string& name, const std::string& sql) {
  const auto dir = test::scratch_dir(name);
  const std::string path = (dir / "edited.db3").string();
  std::filesystem::copy_file(ros_data("webots_range_0.db3"), path);
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open(path.c_str(), &db), SQLITE_OK);
  char* error = nullptr;
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &error), SQLITE_OK) << (error ? error : "");
  sqlite3_free(error);
  sqlite3_close(db);
  return path;
}

// Was a segfault (exit 139): the statement was finalised before the topic name was read for the
// message. Now the error names the file, the topic and the format.
TEST(Rosbag2Sqlite, ATopicNotInCdrIsRefusedByNameNotACrash) {
  const std::string path = edited_webots_bag("json_topic", "UPDATE topics SET serialization_format = 'json' WHERE name = '/rosout'");
  try {
    open_bag(path);
    FAIL() << "opened a bag with a json topic";
  } catch (const BagError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("topic '/rosout' is serialized as 'json', only cdr is understood"), std::string::npos) << what;
  }
}

// A 100 000-character format name is echoed cut to 200 characters.
TEST(Rosbag2Sqlite, AHugeFormatNameIsEchoedCut) {
  const std::string path = edited_webots_bag("long_format", "UPDATE topics SET serialization_format = printf('%.100000c', 'x') WHERE id = 1");
  try {
    open_bag(path);
    FAIL() << "opened a bag with a 100 kB format name";
  } catch (const BagError& e) {
    const std::string what = e.what();
    EXPECT_LT(what.size(), 600u);
    EXPECT_NE(what.find("... (100000 bytes)"), std::string::npos) << what;
  }
}

TEST(BagFormats, UnknownFilesAreRefusedByContent) {
  const auto dir = test::scratch_dir("unknown_format");
  const std::string text = (dir / "notes.bag").string();
  std::ofstream(text) << "not a bag at all\n";
  try {
    open_bag(text);
    FAIL() << "opened a text file";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("neither a ROS 1 bag, an MCAP file nor a rosbag2 sqlite3 database"), std::string::npos) << e.what();
  }
  EXPECT_THROW(open_bag((dir / "missing.mcap").string()), BagError);
}

TEST(BagFormats, Ros1TypeNamesAreSpelledAsRos2) {
  EXPECT_EQ(ros2_type_name("sensor_msgs/Image"), "sensor_msgs/msg/Image");
  EXPECT_EQ(ros2_type_name("sensor_msgs/msg/Range"), "sensor_msgs/msg/Range");
}

}  // namespace
}  // namespace glassfuse::ros

namespace glassfuse::ros {
namespace {

sensor_msgs::msg::Image raw_image(const std::string& encoding, uint32_t w, uint32_t h, std::vector<uint8_t> data, bool big) {
  sensor_msgs::msg::Image m;
  m.encoding(encoding);
  m.width(w);
  m.height(h);
  m.step(static_cast<uint32_t>(data.size() / h));
  m.is_bigendian(big ? 1 : 0);
  m.data(std::move(data));
  return m;
}

TEST(DepthConversion, Float32MetresBecomeMillimetresWithInvalidPixelsCounted) {
  const float metres[6] = {1.25f, std::nanf(""), -1.0f, 70.0f, 0.0f, 4.8204f};
  std::vector<uint8_t> bytes(sizeof(metres));
  std::memcpy(bytes.data(), metres, sizeof(metres));
  DepthConversionStats stats;
  const cv::Mat mm = depth_to_millimetres(raw_image("32FC1", 3, 2, bytes, false), stats);
  EXPECT_EQ(mm.at<uint16_t>(0, 0), 1250);
  EXPECT_EQ(mm.at<uint16_t>(0, 1), 0);  // NaN = no return
  EXPECT_EQ(mm.at<uint16_t>(0, 2), 0);
  EXPECT_EQ(mm.at<uint16_t>(1, 0), 0);  // beyond 65.535 m
  EXPECT_EQ(mm.at<uint16_t>(1, 1), 0);
  EXPECT_EQ(mm.at<uint16_t>(1, 2), 4820);
  EXPECT_EQ(stats.invalid_pixels, 3u);
  EXPECT_EQ(stats.out_of_range_pixels, 1u);
}

TEST(DepthConversion, BigEndian16UC1IsSwappedAndShortDataRefused) {
  DepthConversionStats stats;
  const cv::Mat mm = depth_to_millimetres(raw_image("16UC1", 2, 1, {0x01, 0x02, 0x10, 0x00}, true), stats);
  EXPECT_EQ(mm.at<uint16_t>(0, 0), 0x0102);
  EXPECT_EQ(mm.at<uint16_t>(0, 1), 0x1000);
  auto short_image = raw_image("16UC1", 2, 1, {0x01, 0x02, 0x10, 0x00}, false);
  short_image.height(2);
  try {
    depth_to_millimetres(short_image, stats);
    FAIL() << "accepted an image shorter than height * step";
  } catch (const MessageError& e) {
    EXPECT_NE(std::string(e.what()).find("needs 8 bytes, the message has 4"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace glassfuse::ros
