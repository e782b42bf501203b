// Issue 29 (import): poses from tf (/tf + /tf_static) and nav_msgs/Odometry, composed as tf2 does;
// a sonar-only import (no --depth); sonar limits from the bag's Range; and issue 28: a bag's topic
// names, frame ids and radiation type kept through import -> export. On the real Webots rosbag2
// (odom -> base_link on /tf and /odom, base_link -> camera on /tf_static, Range on /tof and /ps*)
// and the real Spot ROS 1 bag.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cmath>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/ros/bag_import.hpp"
#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/dataset_export.hpp"
#include "glassfuse/ros/mcap_writer.hpp"
#include "glassfuse/ros/messages.hpp"
#include "glassfuse/ros/transform_tree.hpp"
#include "import_test_support.hpp"
#include "ros_test_data.hpp"

namespace glassfuse::ros {
namespace {

namespace fs = std::filesystem;
using test::ros_data;

constexpr int64_t kSecond = 1000000000;

FrameTransform tf_link(const std::string& parent, const std::string& child, int64_t stamp_ns, Eigen::Vector3d t,
                    Eigen::Quaterniond q = Eigen::Quaterniond::Identity()) {
  FrameTransform f;
  f.parent = parent;
  f.child = child;
  f.stamp_ns = stamp_ns;
  f.translation = t;
  f.rotation = q;
  return f;
}

Eigen::Quaterniond yaw(double degrees) { return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::UnitZ())); }

// base_link -> camera as REP 103 optical frames are mounted (and as the Webots bag has it):
// the camera's z (forward) is the body's x, its y (down) the body's -z.
const Eigen::Quaterniond kOptical(0.5, -0.5, 0.5, -0.5);  // w, x, y, z

TransformTree moving_camera() {
  TransformTree tree;
  tree.add(tf_link("world", "base", 1 * kSecond, {0, 0, 0}), false);
  tree.add(tf_link("world", "base", 2 * kSecond, {2, 0, 0}, yaw(90)), false);
  tree.add(tf_link("base", "camera", 0, {0.1, 0, 0.05}, kOptical), true);
  return tree;
}

TEST(TransformTree, ComposesAMovingLinkAndAStaticOneAsTf2Does) {
  const TransformTree tree = moving_camera();
  const auto chain = tree.chain("world", "camera");
  ASSERT_EQ(chain.size(), 2u);
  const auto pose = tree.pose_at(chain, 1500000000, 0);
  ASSERT_TRUE(pose);
  // Halfway: base at (1, 0, 0) turned 45 degrees; the camera 0.1 m ahead and 0.05 m up of it.
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(pose->position.x(), 1 + 0.1 * h, 1e-9);
  EXPECT_NEAR(pose->position.y(), 0.1 * h, 1e-9);
  EXPECT_NEAR(pose->position.z(), 0.05, 1e-9);
  const Eigen::Vector3d forward = pose->orientation * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d down = pose->orientation * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(forward.x(), h, 1e-9);
  EXPECT_NEAR(forward.y(), h, 1e-9);
  EXPECT_NEAR(down.z(), -1, 1e-9);
  // The other way round: world in the camera's frame is the inverse.
  const auto back = tree.pose_at(tree.chain("camera", "world"), 1500000000, 0);
  ASSERT_TRUE(back);
  const Eigen::Vector3d origin = pose->orientation * back->position + pose->position;
  EXPECT_NEAR(origin.norm(), 0, 1e-9);
  // One stamp per moving sample; the static link adds none.
  EXPECT_EQ(tree.stamps(chain), (std::vector<int64_t>{1 * kSecond, 2 * kSecond}));
  EXPECT_EQ(tree.root_of("camera"), "world");
}

TEST(TransformTree, BeyondTheSamplesOnlyWithinTheTolerance) {
  const TransformTree tree = moving_camera();
  const auto chain = tree.chain("", "camera");  // "" = the root
  EXPECT_TRUE(tree.pose_at(chain, 950000000, 100000000));
  EXPECT_FALSE(tree.pose_at(chain, 850000000, 100000000));
  EXPECT_TRUE(tree.pose_at(chain, 2050000000, 100000000));
  EXPECT_FALSE(tree.pose_at(chain, 2050000000, 0));
}

TEST(TransformTree, ThroughACommonAncestor) {
  TransformTree tree;
  tree.add(tf_link("map", "a", 0, {1, 0, 0}), true);
  tree.add(tf_link("map", "b", 0, {0, 2, 0}, yaw(90)), true);
  const auto chain = tree.chain("a", "b");
  ASSERT_EQ(chain.size(), 2u);
  const auto pose = tree.pose_at(chain, 5, 0);
  ASSERT_TRUE(pose);
  EXPECT_NEAR(pose->position.x(), -1, 1e-12);
  EXPECT_NEAR(pose->position.y(), 2, 1e-12);
}

TEST(TransformTree, RefusesUnknownFramesTwoParentsAndBadSamples) {
  TransformTree tree = moving_camera();
  try {
    tree.chain("world", "kamera");
    ADD_FAILURE() << "an unknown frame was looked up";
  } catch (const TransformError& e) {
    EXPECT_NE(std::string(e.what()).find("'kamera' is in no transform of the bag; its frames are: 'base', 'camera', 'world'"),
              std::string::npos)
        << e.what();
  }
  tree.add(tf_link("elsewhere", "island", 0, {0, 0, 0}), true);
  EXPECT_THROW(tree.chain("world", "island"), TransformError);
  tree.add(tf_link("nan", "x", 0, {NAN, 0, 0}), true);
  tree.add(tf_link("w", "y", 0, {0, 0, 0}, Eigen::Quaterniond(2, 0, 0, 0)), true);
  EXPECT_EQ(tree.refused(), 2u);
  tree.add(tf_link("other", "base", 0, {0, 0, 0}), true);
  try {
    tree.chain("world", "camera");
    ADD_FAILURE() << "a frame with two parents was composed";
  } catch (const TransformError& e) {
    EXPECT_NE(std::string(e.what()).find("'base' has 2 parents"), std::string::npos) << e.what();
  }
}

// The same TFMessage in ROS 1 serialization (packed, a header seq) and in CDR (aligned) decodes alike.
TEST(TransformMessages, Ros1AndCdrDecodeTheSameTransforms) {
  std::vector<uint8_t> ros1;
  const auto put = [&](const void* p, size_t n) { ros1.insert(ros1.end(), static_cast<const uint8_t*>(p), static_cast<const uint8_t*>(p) + n); };
  const auto u32 = [&](uint32_t v) { put(&v, 4); };
  const auto f64 = [&](double v) { put(&v, 8); };
  const auto str = [&](const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    put(s.data(), s.size());
  };
  std::vector<uint8_t> cdr_bytes(1024);
  eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(cdr_bytes.data()), cdr_bytes.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::LITTLE_ENDIANNESS, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  u32(2);
  cdr.serialize(uint32_t{2});
  for (int i = 0; i < 2; ++i) {
    const std::string parent = i == 0 ? "odom" : "base_link", child = i == 0 ? "base_link" : "left wheel";
    const double v[7] = {1.5 + i, -2, 0.25, 0, 0, std::sqrt(0.5), std::sqrt(0.5)};
    u32(7);  // seq
    u32(100 + i);
    u32(250000000);
    str(parent);
    str(child);
    for (double x : v) f64(x);
    cdr.serialize(int32_t{100 + i});
    cdr.serialize(uint32_t{250000000});
    cdr.serialize(parent);
    cdr.serialize(child);
    for (double x : v) cdr.serialize(x);
  }
  cdr_bytes.resize(cdr.getSerializedDataLength());
  const auto a = decode_tf_message(ros1, Serialization::ros1);
  const auto b = decode_tf_message(cdr_bytes, Serialization::cdr);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a[i].stamp_ns, (100 + static_cast<int64_t>(i)) * kSecond + 250000000);
    EXPECT_EQ(a[i].stamp_ns, b[i].stamp_ns);
    EXPECT_EQ(a[i].parent, b[i].parent);
    EXPECT_EQ(a[i].child, b[i].child);
    EXPECT_EQ(a[i].translation, b[i].translation);
    EXPECT_EQ(a[i].rotation.coeffs(), b[i].rotation.coeffs());
  }
  EXPECT_EQ(b[1].child, "left wheel");
  EXPECT_EQ(b[1].translation.x(), 2.5);
  // Cut short, and a count no message could hold: errors, not reads past the end.
  ros1.resize(ros1.size() - 3);
  EXPECT_THROW(decode_tf_message(ros1, Serialization::ros1), MessageError);
  std::vector<uint8_t> huge{0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f};
  EXPECT_THROW(decode_tf_message(huge, Serialization::cdr), MessageError);
}

ImportOptions webots_options(const fs::path& dir, const std::string& name) {
  ImportOptions o;
  o.bag = ros_data("webots_range_0.db3");
  o.out = (dir / name).string();
  o.range_topic = "/tof";
  o.stamps = StampSource::bag;  // the Range headers start at sim time 0
  return o;
}

TEST(ImportPoses, SonarOnlyWebotsBagWithTheCameraPosesFromTf) {
  const auto dir = test::scratch_dir("poses_tf");
  ImportOptions o = webots_options(dir, "tf");
  o.pose_frame = "camera";
  o.world_frame = "odom";
  const ImportSummary s = import_bag(o);
  EXPECT_TRUE(s.sonar_only);
  EXPECT_EQ(s.sonar_limits_differ, 0u);
  EXPECT_EQ(s.pose_chain, "odom -> base_link -> camera");
  const io::Dataset d = io::Dataset::open(o.out);
  EXPECT_FALSE(d.info().has_camera());
  EXPECT_TRUE(d.frames().empty());
  EXPECT_EQ(d.sonar().size(), 809u);
  // The limits are the bag's Range's (min 0, max 2 m, 0.44 rad), not the MB1020 defaults.
  EXPECT_TRUE(d.info().sonar_limits_known);
  EXPECT_NEAR(d.info().sonar_min_range, 0.0, 1e-6);
  EXPECT_NEAR(d.info().sonar_max_range, 2.0, 1e-6);
  EXPECT_NEAR(d.info().sonar_field_of_view, 0.44, 1e-6);
  for (const char* folder : {"depth", "gt", "gt_depth", "amplitude"}) EXPECT_FALSE(fs::exists(fs::path(o.out) / folder)) << folder;
  // A pose per odom -> base_link transform on /tf (the wheels' links are not on the chain): 780
  // /tf messages hold it (sqlite: the 100-byte messages, one transform each).
  EXPECT_EQ(s.poses, d.poses().size());
  EXPECT_EQ(d.poses().size(), 780u);
  EXPECT_EQ(s.poses_unresolved, 0u);
  for (const CameraPose& p : d.poses()) {
    // The robot drives on the floor: the camera 0.028 m up, looking level, its y axis down.
    EXPECT_NEAR(p.position.z(), 0.028, 1e-6);
    EXPECT_NEAR((p.orientation * Eigen::Vector3d::UnitZ()).z(), 0.0, 1e-6);
    EXPECT_NEAR((p.orientation * Eigen::Vector3d::UnitY()).z(), -1.0, 1e-6);
  }
  // And against the Odometry on /odom (another topic, decoded by another path): the camera is
  // 0.03 m ahead of base_link, wherever the robot is.
  ImportOptions odom = webots_options(dir, "odom");
  odom.pose_topic = "/odom";
  const ImportSummary so = import_bag(odom);
  EXPECT_EQ(so.pose_chain, "odom -> base_link");
  const io::Dataset base = io::Dataset::open(odom.out);
  EXPECT_EQ(base.info().bag.pose.topic, "/odom");  // noted after dataset.yaml was first written
  EXPECT_EQ(base.info().bag.pose.frame_id, "odom");
  EXPECT_EQ(d.info().bag.pose.topic, "/tf");
  EXPECT_EQ(d.info().bag.range.topic, "/tof");
  ASSERT_GT(base.poses().size(), 700u);
  PoseHistory history(base.poses().size());
  for (const auto& p : base.poses()) history.push(p);
  size_t compared = 0;
  double travelled = 0;
  for (const CameraPose& p : d.poses()) {
    const auto b = history.at(p.stamp_ns, 50000000);
    if (!b) continue;
    const Eigen::Vector3d expected = b->position + b->orientation * Eigen::Vector3d(0.03, 0, 0.028);
    EXPECT_NEAR((p.position - expected).norm(), 0, 0.002) << p.stamp_ns;
    travelled = std::max(travelled, b->position.norm());
    ++compared;
  }
  EXPECT_GT(compared, 700u);
  EXPECT_GT(travelled, 0.1);  // the robot moved: the check compares poses, not origins
}

TEST(ImportPoses, OdometryThroughTfStaticToTheCamera) {
  const auto dir = test::scratch_dir("poses_odom_tf");
  ImportOptions o = webots_options(dir, "ds");
  o.pose_topic = "/odom";
  o.pose_frame = "camera";
  const ImportSummary s = import_bag(o);
  EXPECT_EQ(s.pose_chain, "odom -> base_link -> camera");
  const io::Dataset d = io::Dataset::open(o.out);
  ASSERT_GT(d.poses().size(), 700u);
  for (const CameraPose& p : d.poses()) EXPECT_NEAR(p.position.z(), 0.028, 1e-6);
}

TEST(ImportPoses, BadFramesAndMessagesAreRefusedWithTheirName) {
  const auto dir = test::scratch_dir("poses_refused");
  ImportOptions o = webots_options(dir, "unknown");
  o.pose_frame = "camera_optical";
  test::expect_refused(o, "poses: frame 'camera_optical' is in no transform of the bag; its frames are: ");
  o.pose_frame = "camera";
  o.world_frame = "map";
  test::expect_refused(o, "frame 'map' is in no transform");
  // A /tf message cut short names its topic and index: below what its count of transforms needs,
  // and inside its second transform.
  const auto cut = [&](const std::string& name, int bytes) {
    const std::string bag = (dir / (name + ".db3")).string();
    fs::copy_file(ros_data("webots_range_0.db3"), bag);
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open(bag.c_str(), &db), SQLITE_OK);
    const std::string sql = "UPDATE messages SET data = substr(data, 1, " + std::to_string(bytes) +
                            ") WHERE id = (SELECT min(id) FROM messages WHERE topic_id = (SELECT id FROM topics WHERE name = '/tf'))";
    EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
    ImportOptions c = webots_options(dir, name);
    c.bag = bag;
    c.pose_frame = "camera";
    return c;
  };
  test::expect_refused(cut("cut60", 60), "/tf message #0 (tf2_msgs/msg/TFMessage): TFMessage claims 2 transforms in 60 bytes");
  test::expect_refused(cut("cut180", 180), "/tf message #0 (tf2_msgs/msg/TFMessage): TFMessage: CDR of 180 bytes does not decode");
  // Neither a depth nor a range topic: nothing to make a dataset of.
  o = webots_options(dir, "no_depth_no_range");
  o.range_topic.clear();
  test::expect_refused(o, "give --depth TOPIC, or --range TOPIC for a sonar-only dataset");
}

// PoseStamped as given: a pose off unit length is skipped and counted (process would refuse the
// whole poses.csv for it), poses received out of stamp order are written in order, and
// --pose-frame does not go with it (it names no child frame). Range limits that change are counted.
TEST(ImportPoses, PoseStampedIsCheckedSortedAndNotMixedWithTf) {
  const auto dir = test::scratch_dir("pose_stamped");
  const std::string file = (dir / "poses.mcap").string();
  {
    McapWriter w(file, McapCompression::none);
    const uint16_t range = w.add_ros2_channel("/sonar", "sensor_msgs/msg/Range");
    const uint16_t pose = w.add_ros2_channel("/p", "geometry_msgs/msg/PoseStamped");
    const int64_t stamps[] = {3 * kSecond, 1 * kSecond, 2 * kSecond};
    const double qw[] = {1.0, 1.0, 2.0};  // the third is 100 % off unit length
    for (int i = 0; i < 3; ++i) {
      SonarReading r;
      r.range_m = 1.0 + i;
      r.stamp_ns = (i + 1) * kSecond;
      r.min_range_m = 0.2;
      r.max_range_m = i == 2 ? 5.0 : 4.0;  // a driver that changed its limits: counted, the first's kept
      w.write(range, static_cast<uint64_t>(r.stamp_ns), static_cast<uint64_t>(r.stamp_ns), encode_cdr(range_message(r, 0.5, "sonar_link")));
      geometry_msgs::msg::PoseStamped p;
      p.header().stamp(to_time(stamps[i]));
      p.header().frame_id("map");
      p.pose().position().x(static_cast<double>(i));
      p.pose().orientation().w(qw[i]);
      w.write(pose, static_cast<uint64_t>(r.stamp_ns), static_cast<uint64_t>(r.stamp_ns), encode_cdr(p));
    }
    w.close();
  }
  ImportOptions o;
  o.bag = file;
  o.out = (dir / "ds").string();
  o.range_topic = "/sonar";
  o.pose_topic = "/p";
  const ImportSummary s = import_bag(o);
  EXPECT_EQ(s.poses, 2u);
  EXPECT_EQ(s.poses_refused, 1u);
  const io::Dataset d = io::Dataset::open(o.out);
  ASSERT_EQ(d.poses().size(), 2u);
  EXPECT_EQ(d.poses()[0].stamp_ns, 1 * kSecond);
  EXPECT_EQ(d.poses()[0].position.x(), 1.0);
  EXPECT_EQ(d.poses()[1].stamp_ns, 3 * kSecond);
  EXPECT_NEAR(d.info().sonar_max_range, 4.0, 1e-6);
  EXPECT_EQ(s.sonar_limits_differ, 1u);
  EXPECT_EQ(d.info().bag.range.frame_id, "sonar_link");
  EXPECT_EQ(d.info().bag.pose.frame_id, "map");
  ImportOptions framed = o;
  framed.out = (dir / "framed").string();
  framed.pose_frame = "camera";
  test::expect_refused(framed, "--pose /p is a PoseStamped, which names no child frame");
}

TEST(ImportPoses, ASonarOnlyDatasetIsRefusedByWhatNeedsFrames) {
  const auto dir = test::scratch_dir("sonar_only");
  const ImportOptions o = webots_options(dir, "ds");
  import_bag(o);
  const io::Dataset d = io::Dataset::open(o.out);
  try {
    io::require_depth_frames(d, "process");
    ADD_FAILURE() << "a sonar-only dataset was taken for processing";
  } catch (const io::DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("no depth frames and no camera (a sonar-only dataset): nothing for process to do"),
              std::string::npos)
        << e.what();
  }
}

// Every message of `topic` in the file as Range messages (our reader on an MCAP we wrote).
std::vector<sensor_msgs::msg::Range> ranges_in(const std::string& path, const std::string& topic, std::vector<std::string>& topics) {
  auto bag = open_bag(path);
  for (const auto& t : bag->topics()) topics.push_back(t.name + " " + t.type);
  std::vector<sensor_msgs::msg::Range> out;
  BagMessage m;
  while (bag->next(m)) {
    if (m.topic->name != topic) continue;
    sensor_msgs::msg::Range r;
    decode(m.data, m.topic->serialization, r);
    out.push_back(r);
  }
  return out;
}

// Issue 28: INFRARED became ULTRASOUND, /ps3 became /sonar/range, its frame_id 'sonar'.
TEST(ImportExport, ARos2BagKeepsItsTopicFrameIdAndRadiationType) {
  const auto dir = test::scratch_dir("names_ros2");
  ImportOptions o = webots_options(dir, "ds");
  o.range_topic = "/ps3";
  import_bag(o);
  const io::Dataset d = io::Dataset::open(o.out);
  EXPECT_EQ(d.info().bag.range.topic, "/ps3");
  EXPECT_EQ(d.info().bag.file, "webots_range_0.db3");
  ASSERT_TRUE(d.info().bag.radiation_type);
  const std::string mcap = (dir / "out.mcap").string();
  Ros2Topics unnamed;  // what `export` passes for topics not given on its command line
  unnamed.depth.clear();
  unnamed.camera_info.clear();
  unnamed.range.clear();
  unnamed.amplitude.clear();
  export_dataset_mcap(o.out, "", mcap, McapCompression::zstd, unnamed);
  std::vector<std::string> topics;
  const auto original = ranges_in(o.bag, "/ps3", topics);
  topics.clear();
  const auto exported = ranges_in(mcap, "/ps3", topics);
  ASSERT_EQ(original.size(), 809u);
  ASSERT_EQ(exported.size(), original.size());
  for (size_t i = 0; i < exported.size(); ++i) {
    EXPECT_EQ(exported[i].header().frame_id(), original[i].header().frame_id());
    EXPECT_EQ(exported[i].radiation_type(), original[i].radiation_type());
  }
  EXPECT_EQ(exported[0].header().frame_id(), "ps3");
  EXPECT_EQ(exported[0].radiation_type(), sensor_msgs::msg::Range_Constants::INFRARED);
  EXPECT_EQ(std::count(topics.begin(), topics.end(), "/sonar/range sensor_msgs/msg/Range"), 0);
  // A topic given by the caller wins over the bag's.
  Ros2Topics named = unnamed;
  named.range = "/sonar/front";
  const std::string renamed = (dir / "renamed.mcap").string();
  export_dataset_mcap(o.out, "", renamed, McapCompression::none, named);
  topics.clear();
  EXPECT_EQ(ranges_in(renamed, "/sonar/front", topics).size(), 809u);
  // The independent reader sees the same.
  std::string out;
  REQUIRE_MCAP_CHECK("read '" + mcap + "'", out);
  size_t ps3 = 0;
  for (const std::string& line : test::lines(out)) {
    if (line.find("\"topic\":\"/ps3\"") == std::string::npos) continue;
    EXPECT_NE(line.find("\"frame_id\":\"ps3\""), std::string::npos) << line;
    EXPECT_NE(line.find("\"radiation_type\":1"), std::string::npos) << line;
    ++ps3;
  }
  EXPECT_EQ(ps3, 809u);
}

TEST(ImportExport, ARos1BagKeepsItsDepthTopicAndFrameId) {
  const auto dir = test::scratch_dir("names_ros1");
  const ImportOptions o = test::spot_options(dir);
  import_bag(o);
  const io::Dataset d = io::Dataset::open(o.out);
  EXPECT_FALSE(d.info().sonar_limits_known);  // no Range: dataset.yaml says no limits it never measured
  // The bag's frame_id, as its own reader gives it.
  auto bag = open_bag(o.bag);
  BagMessage m;
  std::string frame_id;
  while (bag->next(m)) {
    if (m.topic->name != o.depth_topic) continue;
    sensor_msgs::msg::Image image;
    decode(m.data, m.topic->serialization, image);
    frame_id = image.header().frame_id();
  }
  ASSERT_FALSE(frame_id.empty());
  EXPECT_EQ(d.info().bag.depth.frame_id, frame_id);
  Ros2Topics unnamed;
  unnamed.depth.clear();
  unnamed.camera_info.clear();
  unnamed.range.clear();
  unnamed.amplitude.clear();
  const std::string mcap = (dir / "out.mcap").string();
  export_dataset_mcap(o.out, "", mcap, McapCompression::zstd, unnamed);
  auto exported = open_bag(mcap);
  size_t images = 0;
  while (exported->next(m)) {
    if (m.topic->type != "sensor_msgs/msg/Image") continue;
    EXPECT_EQ(m.topic->name, o.depth_topic);
    sensor_msgs::msg::Image image;
    decode(m.data, m.topic->serialization, image);
    EXPECT_EQ(image.header().frame_id(), frame_id);
    ++images;
  }
  EXPECT_EQ(images, 1u);
  std::string out;
  REQUIRE_MCAP_CHECK("read '" + mcap + "'", out);
  EXPECT_NE(out.find("\"topic\":\"/spot/depth/frontleft/image\""), std::string::npos) << out.substr(0, 400);
  EXPECT_NE(out.find("\"frame_id\":\"" + frame_id + "\""), std::string::npos) << out.substr(0, 400);
}

}  // namespace
}  // namespace glassfuse::ros
