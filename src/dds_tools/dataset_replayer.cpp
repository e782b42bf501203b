#include "glassfuse/dds_tools/dataset_replayer.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "DepthFramePubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "glassfuse/components/map_messages.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/dds/writer.hpp"

namespace glassfuse::dds_tools {

namespace {

struct Event {
  enum Kind { kPose, kSonar, kFrame };  // at one stamp, in this order: the node may use both for the frame
  int64_t stamp_ns;
  Kind kind;
  size_t index;
};

std::vector<Event> timeline(const io::Dataset& dataset) {
  std::vector<Event> events;
  for (size_t i = 0; i < dataset.frames().size(); ++i) events.push_back({dataset.frames()[i].stamp_ns, Event::kFrame, i});
  for (size_t i = 0; i < dataset.sonar().size(); ++i) events.push_back({dataset.sonar()[i].stamp_ns, Event::kSonar, i});
  for (size_t i = 0; i < dataset.poses().size(); ++i) events.push_back({dataset.poses()[i].stamp_ns, Event::kPose, i});
  // A reading or pose stamped with a frame goes first: the node may use it for that frame.
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    return a.stamp_ns != b.stamp_ns ? a.stamp_ns < b.stamp_ns : a.kind < b.kind;
  });
  return events;
}

// Recorded frame period, median of the gaps; 0.1 s for a single frame.
double recorded_period_s(const io::Dataset& dataset) {
  std::vector<int64_t> gaps;
  for (size_t i = 1; i < dataset.frames().size(); ++i) {
    gaps.push_back(dataset.frames()[i].stamp_ns - dataset.frames()[i - 1].stamp_ns);
  }
  if (gaps.empty()) return 0.1;
  std::nth_element(gaps.begin(), gaps.begin() + static_cast<long>(gaps.size() / 2), gaps.end());
  return std::max<int64_t>(gaps[gaps.size() / 2], 1) * 1e-9;
}

}  // namespace

ReplayStats replay_dataset(dds::Participant& participant, const io::Dataset& dataset, const ReplayOptions& options) {
  using namespace std::chrono;
  ReplayStats stats;
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth_writer(participant, options.depth_topic, "depth_writer");
  dds::Writer<msg::Range, msg::RangePubSubType> range_writer(participant, options.range_topic, "range_writer");
  std::unique_ptr<dds::Writer<msg::PoseStamped, msg::PoseStampedPubSubType>> pose_writer;
  if (!dataset.poses().empty()) {
    pose_writer = std::make_unique<dds::Writer<msg::PoseStamped, msg::PoseStampedPubSubType>>(participant, options.pose_topic,
                                                                                               "pose_writer");
  }
  stats.subscriber_matched = options.wait_for_subscriber_ms <= 0 ||
                             depth_writer.wait_for_readers(1, milliseconds(options.wait_for_subscriber_ms));
  if (!stats.subscriber_matched || dataset.frames().empty()) return stats;

  const std::vector<Event> events = timeline(dataset);
  const double period_s = recorded_period_s(dataset);
  const double speed = options.rate_hz > 0 ? options.rate_hz * period_s : 1.0;
  const int64_t t0 = events.front().stamp_ns;
  const int64_t span = events.back().stamp_ns - t0 + static_cast<int64_t>(period_s * 1e9);  // one loop
  const auto start_steady = steady_clock::now();
  const int64_t start_wall = msg_conversion::wall_clock_ns();
  const size_t frames_per_loop = dataset.frames().size();

  msg::DepthFrame frame;
  msg::Range range;
  msg::PoseStamped pose_message;
  range.header().frame_id("sonar");
  range.field_of_view(static_cast<float>(dataset.info().sonar_field_of_view));
  range.min_range(static_cast<float>(dataset.info().sonar_min_range));
  range.max_range(static_cast<float>(dataset.info().sonar_max_range));
  auto stopped = [&] { return options.stop != nullptr && options.stop->load(); };

  for (int loop = 0; !stopped(); ++loop) {
    for (const Event& e : events) {
      if (stopped()) break;
      const double offset_s = (static_cast<double>(e.stamp_ns - t0) + static_cast<double>(span) * loop) * 1e-9 / speed;
      const int64_t stamp = start_wall + static_cast<int64_t>(offset_s * 1e9);
      cv::Mat depth;
      if (e.kind == Event::kFrame) depth = dataset.load_depth(e.index);  // decoded before the wait, not after
      std::this_thread::sleep_until(start_steady + duration_cast<steady_clock::duration>(duration<double>(offset_s)));
      if (e.kind == Event::kPose) {
        CameraPose pose = dataset.poses()[e.index];
        pose.stamp_ns = stamp;
        map_messages::fill_pose(pose, "world", ++stats.poses, pose_message);
        if (!pose_writer->write(pose_message)) ++stats.write_failures;
      } else if (e.kind == Event::kFrame) {
        const uint64_t seq = static_cast<uint64_t>(loop) * frames_per_loop + static_cast<uint64_t>(dataset.frames()[e.index].index);
        msg_conversion::fill_depth_frame(depth, dataset.info().intrinsics, stamp, seq, "tof", frame);
        if (depth_writer.write(frame)) {
          ++stats.frames;
        } else {
          ++stats.write_failures;
        }
        if (options.on_frame_sent) options.on_frame_sent(seq);
      } else {
        range.header().stamp(msg_conversion::to_time(stamp));
        range.header().seq(range.header().seq() + 1);
        range.range(static_cast<float>(dataset.sonar()[e.index].range_m));
        if (range_writer.write(range)) {
          ++stats.sonar;
        } else {
          ++stats.write_failures;
        }
      }
    }
    stats.loops = loop + 1;
    if (!options.loop) break;
  }
  return stats;
}

}  // namespace glassfuse::dds_tools
