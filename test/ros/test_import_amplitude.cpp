// `import --amplitude TOPIC` and export's amplitude topic: a bag's mono16 amplitude images become the
// dataset's amplitude column, each paired with the depth image of its header stamp, in whichever
// order the two were recorded; a dataset with amplitude survives export -> import pixel for pixel.
#include <gtest/gtest.h>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/ros/bag_import.hpp"
#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/dataset_export.hpp"
#include "glassfuse/ros/mcap_writer.hpp"
#include "ros_test_data.hpp"

namespace glassfuse::ros {
namespace {

namespace fs = std::filesystem;

constexpr uint64_t kT0 = 5'000'000'000ULL, kPeriod = 100'000'000ULL;

sensor_msgs::msg::Image depth_image(int i) {
  return image_message(cv::Mat(4, 6, CV_16UC1, cv::Scalar(1000 + i)), static_cast<int64_t>(kT0 + i * kPeriod), "tof");
}

sensor_msgs::msg::Image amplitude_image(uint64_t stamp, uint16_t value, int width = 6, int height = 4,
                                        const char* encoding = "mono16") {
  sensor_msgs::msg::Image m = image_message(cv::Mat(height, width, CV_16UC1, cv::Scalar(value)), static_cast<int64_t>(stamp), "tof");
  m.encoding(encoding);
  return m;
}

ImportOptions options_for(const std::string& bag, const fs::path& dir) {
  ImportOptions o;
  o.bag = bag;
  o.out = (dir / "dataset").string();
  o.depth_topic = "/d";
  o.amplitude_topic = "/a";
  o.intrinsics = CameraIntrinsics{5, 5, 3, 2};
  return o;
}

// Writes /d and /a as a driver's recording might hold them; `write` gets (depth, amplitude) channels.
template <class Write>
std::string bag_of(const fs::path& dir, Write write) {
  const std::string file = (dir / "in.mcap").string();
  McapWriter w(file, McapCompression::none);
  const uint16_t depth = w.add_ros2_channel("/d", "sensor_msgs/msg/Image");
  const uint16_t amplitude = w.add_ros2_channel("/a", "sensor_msgs/msg/Image");
  write(w, depth, amplitude);
  w.close();
  return file;
}

TEST(ImportAmplitude, EachAmplitudeGoesToTheDepthFrameOfItsStampWhateverTheOrder) {
  const auto dir = test::scratch_dir("amplitude_order");
  const std::string bag = bag_of(dir, [](McapWriter& w, uint16_t depth, uint16_t amplitude) {
    uint64_t log = kT0;
    auto put = [&](uint16_t channel, const sensor_msgs::msg::Image& m) { w.write(channel, log++, 0, encode_cdr(m)); };
    put(depth, depth_image(0));                                 // 0: depth, then its amplitude
    put(amplitude, amplitude_image(kT0, 500));
    put(amplitude, amplitude_image(kT0 + kPeriod, 501));        // 1: the amplitude first
    put(depth, depth_image(1));
    put(depth, depth_image(2));                                 // 2: no amplitude ever
    put(amplitude, amplitude_image(kT0 + 2 * kPeriod + 7, 9));  // a stamp no depth image has
    put(depth, depth_image(3));                                 // 3: its amplitude two frames later
    put(depth, depth_image(4));
    put(amplitude, amplitude_image(kT0 + 3 * kPeriod, 503));
    put(amplitude, amplitude_image(kT0 + 4 * kPeriod, 504));
  });
  const ImportOptions o = options_for(bag, dir);
  const ImportSummary s = import_bag(o);
  EXPECT_EQ(s.frames, 5u);
  EXPECT_EQ(s.frames_with_amplitude, 4u);
  EXPECT_EQ(s.amplitude_unmatched, 1u);
  EXPECT_NE(describe(s).find("amplitude: 4 of 5 frames with the amplitude of their stamp, 1 amplitude images matched no depth"),
            std::string::npos)
      << describe(s);
  const io::Dataset d = io::Dataset::open(o.out);
  ASSERT_EQ(d.frames().size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(d.frames()[i].stamp_ns, static_cast<int64_t>(kT0 + i * kPeriod)) << "frames keep their order";
    EXPECT_EQ(d.load_depth(i).at<uint16_t>(0, 0), 1000 + i);
    const cv::Mat a = d.load_amplitude(i);
    if (i == 2) {
      EXPECT_TRUE(a.empty());
      continue;
    }
    ASSERT_FALSE(a.empty()) << "frame " << i;
    EXPECT_EQ(a.at<uint16_t>(3, 5), 500 + i) << "frame " << i;
  }
  for (const auto& t : s.ignored) EXPECT_NE(t.topic, "/a") << "the amplitude topic was read, not skipped";
}

TEST(ImportAmplitude, WithoutTheOptionTheTopicIsSkippedAndTheDatasetHasNoColumn) {
  const auto dir = test::scratch_dir("amplitude_not_asked");
  const std::string bag = bag_of(dir, [](McapWriter& w, uint16_t depth, uint16_t amplitude) {
    w.write(depth, kT0, 0, encode_cdr(depth_image(0)));
    w.write(amplitude, kT0 + 1, 0, encode_cdr(amplitude_image(kT0, 500)));
  });
  ImportOptions o = options_for(bag, dir);
  o.amplitude_topic.clear();
  const ImportSummary s = import_bag(o);
  ASSERT_EQ(s.ignored.size(), 1u);
  EXPECT_EQ(s.ignored[0].topic, "/a");
  EXPECT_TRUE(io::Dataset::open(o.out).load_amplitude(0).empty());
}

TEST(ImportAmplitude, AnAmplitudeOfAnotherEncodingOrSizeIsRefusedNamingTheMessage) {
  const auto dir = test::scratch_dir("amplitude_refused");
  const auto refusal = [&](const sensor_msgs::msg::Image& bad) {
    const std::string bag = bag_of(dir, [&](McapWriter& w, uint16_t depth, uint16_t amplitude) {
      w.write(depth, kT0, 0, encode_cdr(depth_image(0)));
      w.write(amplitude, kT0 + 1, 0, encode_cdr(bad));
    });
    const ImportOptions o = options_for(bag, dir);
    std::string why;
    try {
      import_bag(o);
    } catch (const BagError& e) {
      why = e.what();
    }
    EXPECT_FALSE(fs::exists(o.out)) << "nothing is left behind";
    fs::remove(bag);
    return why;
  };
  sensor_msgs::msg::Image rgb = image_message(cv::Mat(4, 6, CV_8UC1, cv::Scalar(1)), static_cast<int64_t>(kT0), "tof");
  rgb.encoding("mono8");
  EXPECT_NE(refusal(rgb).find("/a message #0 (sensor_msgs/msg/Image): encoding 'mono8' is not an amplitude encoding (mono16, 16UC1)"),
            std::string::npos)
      << refusal(rgb);
  const std::string small = refusal(amplitude_image(kT0, 500, 3, 2));
  EXPECT_NE(small.find("/a message #0 (sensor_msgs/msg/Image): amplitude 3x2 beside a depth image of 6x4"), std::string::npos)
      << small;
  // A topic of another type is refused up front, as for every other option.
  const std::string bag = bag_of(dir, [](McapWriter& w, uint16_t depth, uint16_t) { w.write(depth, kT0, 0, encode_cdr(depth_image(0))); });
  ImportOptions o = options_for(bag, dir);
  o.amplitude_topic = "/missing";
  try {
    import_bag(o);
    ADD_FAILURE() << "imported";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("topic '/missing' (--amplitude) is not in the bag"), std::string::npos) << e.what();
  }
}

TEST(ImportAmplitude, ADatasetWithAmplitudeSurvivesExportAndImportPixelForPixel) {
  const auto dir = test::scratch_dir("amplitude_round_trip");
  io::DatasetInfo info;
  info.width = 6;
  info.height = 4;
  info.intrinsics = {5, 5, 3, 2};
  {
    io::DatasetWriter writer((dir / "original").string(), info);
    for (int i = 0; i < 3; ++i) {
      cv::Mat amplitude(4, 6, CV_16UC1, cv::Scalar(700 + i));
      amplitude.at<uint16_t>(1, 2) = 65535;  // saturated
      writer.add_frame(i, static_cast<int64_t>(kT0 + i * kPeriod), cv::Mat(4, 6, CV_16UC1, cv::Scalar(1200 + i)), cv::Mat(),
                       cv::Mat(), i == 1 ? cv::Mat() : amplitude);
    }
    writer.add_sonar(static_cast<int64_t>(kT0), 1.2);
    writer.close();
  }
  const std::string mcap = (dir / "out.mcap").string();
  const ExportSummary e = export_dataset_mcap((dir / "original").string(), "", mcap, McapCompression::zstd);
  EXPECT_EQ(e.frames, 3u);
  EXPECT_EQ(e.amplitude, 2u);
  ImportOptions o;
  o.bag = mcap;
  o.out = (dir / "imported").string();
  const Ros2Topics topics;
  o.depth_topic = topics.depth;
  o.camera_info_topic = topics.camera_info;
  o.range_topic = topics.range;
  o.amplitude_topic = topics.amplitude;
  const ImportSummary s = import_bag(o);
  EXPECT_EQ(s.frames, 3u);
  EXPECT_EQ(s.frames_with_amplitude, 2u);
  EXPECT_EQ(s.amplitude_unmatched, 0u);
  const io::Dataset a = io::Dataset::open((dir / "original").string()), b = io::Dataset::open(o.out);
  for (size_t i = 0; i < 3; ++i) {
    const cv::Mat x = a.load_amplitude(i), y = b.load_amplitude(i);
    ASSERT_EQ(x.empty(), y.empty()) << "frame " << i;
    if (!x.empty()) {
      EXPECT_EQ(cv::countNonZero(x != y), 0) << "frame " << i;
    }
  }
}

}  // namespace
}  // namespace glassfuse::ros
