// `glassfuse info`'s library on the real recordings in test/data/ros: its topics, types, counts and
// time span must be what the bags' own tools say. For the ROS 1 bags that is Debian's python3
// `rosbag` module (rosbag info's library, which reads the bag's index), for the rosbag2 .db3 the
// sqlite3 tables themselves (Python's sqlite3), both run here at test time.
#include <gtest/gtest.h>

#include <map>
#include <sstream>

#include "dds_tools/small_dataset.hpp"
#include "glassfuse/info/recording_info.hpp"
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/dataset_export.hpp"
#include "ros/ros_test_data.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;

struct Expected {
  std::string type;
  uint64_t count = 0;
};

// "name|type|count" lines, and "start|end" (seconds or nanoseconds as the tool gives them) first.
struct ToolView {
  std::string span;
  std::map<std::string, Expected> topics;
};

ToolView run_python(const std::string& program) {
  std::string out;
  const std::string command = std::string("'") + GLASSFUSE_SYSTEM_PYTHON + "' -c \"" + program + "\"";
  const int status = run_command(command, out);
  EXPECT_EQ(status, 0) << command << "\n" << out << "\n(needs Debian's python3-rosbag: run scripts/install-deps)";
  ToolView view;
  const auto rows = lines(out);
  if (rows.empty()) return view;
  view.span = rows.front();
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto a = rows[i].find('|'), b = rows[i].rfind('|');
    if (a == std::string::npos || a == b) continue;
    view.topics[rows[i].substr(0, a)] = {rows[i].substr(a + 1, b - a - 1), std::stoull(rows[i].substr(b + 1))};
  }
  return view;
}

ToolView rosbag_view(const std::string& bag) {
  return run_python("import rosbag\nb = rosbag.Bag('" + bag + "')\n"
                    "print('%.6f|%.6f' % (b.get_start_time(), b.get_end_time()))\n"
                    "for t, v in b.get_type_and_topic_info().topics.items(): print('%s|%s|%d' % (t, v.msg_type, v.message_count))\n");
}

ToolView sqlite_view(const std::string& db) {
  return run_python("import sqlite3\nc = sqlite3.connect('" + db + "')\n"
                    "print('%d|%d' % c.execute('SELECT MIN(timestamp), MAX(timestamp) FROM messages').fetchone())\n"
                    "for r in c.execute('SELECT t.name, t.type, COUNT(m.id) FROM topics t LEFT JOIN messages m "
                    "ON m.topic_id = t.id GROUP BY t.id'): print('%s|%s|%d' % r)\n");
}

void expect_same_topics(const info::BagSummary& s, const ToolView& tool) {
  ASSERT_EQ(s.topics.size(), tool.topics.size());
  uint64_t total = 0;
  for (const auto& t : s.topics) {
    ASSERT_TRUE(tool.topics.count(t.name)) << t.name;
    const Expected& e = tool.topics.at(t.name);
    EXPECT_EQ(t.type, ros::ros2_type_name(e.type)) << t.name;
    EXPECT_EQ(t.messages, e.count) << t.name;
    total += e.count;
  }
  EXPECT_EQ(s.messages, total);
  EXPECT_TRUE(s.damage.empty()) << s.damage;
}

TEST(RecordingInfo, Ros1BagsHaveTheTopicsCountsAndSpanRosbagReports) {
  for (const char* name : {"spot_depth_raw.bag", "spot_compressed_depth.bag"}) {
    SCOPED_TRACE(name);
    const info::BagSummary s = info::summarize_bag(ros_data(name));
    const ToolView tool = rosbag_view(ros_data(name));
    EXPECT_EQ(s.format, "ROS 1 bag");
    expect_same_topics(s, tool);
    // rosbag's start/end are the first and last message's receive times, as ours (it gives float seconds).
    const double start = std::stod(tool.span.substr(0, tool.span.find('|')));
    const double end = std::stod(tool.span.substr(tool.span.find('|') + 1));
    EXPECT_NEAR(static_cast<double>(s.start_ns) * 1e-9, start, 1e-6);
    EXPECT_NEAR(static_cast<double>(s.end_ns) * 1e-9, end, 1e-6);
  }
  // As measured when the test was written (python3 -c "import rosbag; ..."): 4 topics, 1 message each.
  const info::BagSummary raw = info::summarize_bag(ros_data("spot_depth_raw.bag"));
  EXPECT_EQ(raw.messages, 4u);
  EXPECT_NEAR(static_cast<double>(raw.end_ns - raw.start_ns) * 1e-9, 1.408, 0.001);
}

TEST(RecordingInfo, Rosbag2DatabaseHasTheTopicsAndCountsOfItsTables) {
  const std::string db = ros_data("webots_range_0.db3");
  const info::BagSummary s = info::summarize_bag(db);
  const ToolView tool = sqlite_view(db);
  EXPECT_EQ(s.format, "rosbag2 sqlite3");
  expect_same_topics(s, tool);
  EXPECT_EQ(std::to_string(s.start_ns) + "|" + std::to_string(s.end_ns), tool.span);
  // sqlite3 webots_range_0.db3 "SELECT COUNT(*) FROM messages": 24374; "... FROM topics": 35, 6 of
  // them without a message.
  EXPECT_EQ(s.messages, 24374u);
  ASSERT_EQ(s.topics.size(), 35u);
  for (const auto& t : s.topics) {
    if (t.name == "/tof") {
      EXPECT_EQ(t.messages, 809u);
    }
    EXPECT_EQ(t.stated, t.messages) << t.name << ": the reader's own count from the table";
  }
  const std::string text = info::bag_text(s);
  EXPECT_NE(text.find("messages:  24374"), std::string::npos) << text;
  EXPECT_NE(text.find("duration:  19.612 s"), std::string::npos) << text;
  EXPECT_NE(text.find("2025-11-29"), std::string::npos) << text;
}

// An MCAP file (what export writes): every topic counted, and the counts its summary states agree.
TEST(RecordingInfo, McapHasTheTopicsAndCountsExportWrote) {
  const auto dir = scratch_dir("info_mcap");
  const std::string dataset = make_small_dataset(dir / "dataset", {0, 100'000'000, 200'000'000, 300'000'000});
  const std::string mcap = (dir / "flight.mcap").string();
  const ros::ExportSummary exported = ros::export_dataset_mcap(dataset, "", mcap, ros::McapCompression::zstd);
  const info::BagSummary s = info::summarize_bag(mcap);
  EXPECT_EQ(s.format, "MCAP");
  EXPECT_EQ(s.messages, exported.messages);
  EXPECT_TRUE(s.damage.empty()) << s.damage;
  const ros::Ros2Topics topics;
  bool depth = false;
  for (const auto& t : s.topics) {
    EXPECT_EQ(t.stated, t.messages) << t.name << ": the summary's count";
    if (t.name == topics.depth) {
      depth = true;
      EXPECT_EQ(t.messages, 4u);
      EXPECT_EQ(t.type, "sensor_msgs/msg/Image");
      EXPECT_NEAR(static_cast<double>(t.last_ns - t.first_ns) * 1e-9, 0.3, 1e-9);
    }
  }
  EXPECT_TRUE(depth) << info::bag_text(s);
}

TEST(RecordingInfo, ACutBagShowsWhatWasReadAndSaysWhereItBroke) {
  const auto dir = scratch_dir("info_cut");
  const std::string cut = (dir / "cut.bag").string();
  write_truncated(ros_data("spot_depth_raw.bag"), cut, file_bytes(ros_data("spot_depth_raw.bag")).size() / 2);
  const info::BagSummary s = info::summarize_bag(cut);
  EXPECT_FALSE(s.damage.empty());
  EXPECT_LT(s.messages, 4u);
  EXPECT_NE(info::bag_text(s).find("damaged:"), std::string::npos);
}

TEST(RecordingInfo, DatasetAndResultFoldersAreDescribed) {
  const auto dir = scratch_dir("info_folders");
  const std::string dataset = make_small_dataset(dir / "dataset", {1'000'000'000, 1'100'000'000, 1'300'000'000});
  EXPECT_EQ(info::kind_of(dataset), info::Kind::dataset);
  const info::DatasetSummary d = info::summarize_dataset(dataset);
  EXPECT_EQ(d.frames.count, 3u);
  EXPECT_DOUBLE_EQ(d.frames.seconds(), 0.3);
  EXPECT_EQ(d.info.width, kSmallWidth);
  EXPECT_EQ(d.truth_masks, 3u);
  EXPECT_EQ(d.poses.count, 0u);
  EXPECT_FALSE(d.scene);
  const std::string text = info::dataset_text(d);
  EXPECT_NE(text.find("3 frames, 1.000 s to 1.300 s (0.300 s"), std::string::npos) << text;
  EXPECT_NE(text.find("32x24 px"), std::string::npos) << text;
  EXPECT_NE(text.find("3 of 3 frames with a glass mask"), std::string::npos) << text;

  // No truth: said so, not "0 of 3".
  io::DatasetInfo bare;
  bare.width = 8;
  bare.height = 6;
  bare.intrinsics = {10, 10, 3.5, 2.5};
  io::DatasetWriter writer((dir / "bare").string(), bare);
  writer.add_frame(0, 0, cv::Mat(6, 8, CV_16UC1, cv::Scalar(900)), cv::Mat(), cv::Mat());
  writer.add_sonar(0, 0.9);
  writer.add_sonar(50'000'000, bare.sonar_max_range);  // no echo
  writer.close();
  const info::DatasetSummary b = info::summarize_dataset((dir / "bare").string());
  EXPECT_EQ(b.sonar.count, 2u);
  EXPECT_EQ(b.sonar_echoes, 1u);
  EXPECT_NE(info::dataset_text(b).find("no ground truth"), std::string::npos);
  EXPECT_NE(info::dataset_text(b).find("1 echoes 0.900 to 0.900 m, 1 no echo"), std::string::npos) << info::dataset_text(b);

  const fs::path result = dir / "result";
  {
    io::ResultWriter w(result.string());
    const cv::Mat fused(kSmallHeight, kSmallWidth, CV_16UC1, cv::Scalar(1500));
    const cv::Mat mask(kSmallHeight, kSmallWidth, CV_8UC1, cv::Scalar(0));
    w.add(0, 1'000'000'000, fused, mask, 1, 400);
    w.add(1, 1'100'000'000, fused, mask, 0, 300);
    w.add(2, 1'300'000'000, fused, mask, 2, 500);
  }
  EXPECT_EQ(info::kind_of(result.string()), info::Kind::result);
  EXPECT_EQ(info::kind_of(dir.string()), info::Kind::parent);
  const info::ResultSummary r = info::summarize_result(result.string());
  EXPECT_EQ(r.frames.count, 3u);
  EXPECT_EQ(r.frames_with_glass, 2u);
  EXPECT_EQ(r.detections, 3u);
  EXPECT_EQ(r.median_processing_us, 400u);
  EXPECT_NE(r.made_by.find("process"), std::string::npos);
  EXPECT_EQ(info::kind_of((dir / "nothing").string()), info::Kind::unknown);
}

}  // namespace
}  // namespace glassfuse::test
