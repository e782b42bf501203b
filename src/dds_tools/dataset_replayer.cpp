#include "glassfuse/dds_tools/dataset_replayer.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "glassfuse/components/map_messages.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/dds_tools/sensor_outlet.hpp"
#include "glassfuse/median.hpp"

namespace glassfuse::dds_tools {

namespace {

struct Event {
  enum Kind { kPose, kSonar, kFrame };  // at one stamp, in this order: the node may use both for the frame
  int64_t stamp_ns;
  Kind kind;
  size_t index;
  double offset_s = 0;  // when to send it, in recorded seconds from the first event, gaps skipped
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

// Exact for any two int64 stamps with later >= earlier (the difference may not fit in int64).
double seconds_between(int64_t earlier, int64_t later) {
  return static_cast<double>(static_cast<uint64_t>(later) - static_cast<uint64_t>(earlier)) * 1e-9;
}

// Each event's send time: the recorded gaps, except that a gap above max_gap_s (a stamp moved by
// a clock jump, a paused recording) becomes one frame period, and is counted.
void schedule(std::vector<Event>& events, double period_s, double max_gap_s, ReplayStats& stats) {
  double offset = 0;
  for (size_t i = 1; i < events.size(); ++i) {
    double gap = seconds_between(events[i - 1].stamp_ns, events[i].stamp_ns);
    if (max_gap_s > 0 && gap > max_gap_s) {
      ++stats.gaps_skipped;
      stats.largest_gap_s = std::max(stats.largest_gap_s, gap);
      gap = std::min(period_s, max_gap_s);
    }
    offset += gap;
    events[i].offset_s = offset;
  }
}

// Sleeps until `when`, waking every 50 ms to see whether a stop was asked for; false if it was.
bool sleep_until_or_stopped(std::chrono::steady_clock::time_point when, const std::function<bool()>& stopped) {
  constexpr auto kSlice = std::chrono::milliseconds(50);
  while (!stopped()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= when) return true;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(when - now, kSlice));
  }
  return false;
}

// Recorded frame period, median of the gaps; 0.1 s for a single frame.
double recorded_period_s(const io::Dataset& dataset) {
  std::vector<double> gaps;
  for (size_t i = 1; i < dataset.frames().size(); ++i) {
    const int64_t a = dataset.frames()[i - 1].stamp_ns, b = dataset.frames()[i].stamp_ns;
    gaps.push_back(a <= b ? seconds_between(a, b) : seconds_between(b, a));
  }
  if (gaps.empty()) return 0.1;
  return std::max(median_in_place(gaps), 1e-9);
}

}  // namespace

ReplayStats replay_dataset(dds::Participant& participant, const io::Dataset& dataset, const ReplayOptions& options) {
  using namespace std::chrono;
  ReplayStats stats;
  auto stopped = [&] { return options.stop != nullptr && options.stop->load(); };
  SensorTopics topics{options.depth_topic, options.range_topic, options.pose_topic, options.ros2, options.node_namespace};
  // No amplitude writer for a depth-only dataset: a matched one makes a ROS 2 node wait for amplitude.
  const auto& frames = dataset.frames();
  const bool has_amplitude =
      std::any_of(frames.begin(), frames.end(), [](const io::DatasetFrame& f) { return !f.amplitude.empty(); });
  if (topics.ros2 && !has_amplitude) topics.ros2->amplitude.clear();
  const auto outlet = make_sensor_outlet(participant, topics, !dataset.poses().empty());
  if (options.wait_for_subscriber_ms <= 0) {
    stats.subscriber_matched = true;
  } else {
    // In slices, so a stop request ends the wait at once.
    const auto until = steady_clock::now() + milliseconds(options.wait_for_subscriber_ms);
    while (!stats.subscriber_matched && !stopped() && steady_clock::now() < until) {
      stats.subscriber_matched = outlet->wait_for_readers(milliseconds(50));
    }
  }
  if (!stats.subscriber_matched || dataset.frames().empty()) return stats;

  std::vector<Event> events = timeline(dataset);
  const double period_s = recorded_period_s(dataset);
  const double speed = options.rate_hz > 0 ? options.rate_hz * period_s : 1.0;
  schedule(events, period_s, options.max_gap_s, stats);
  const double span_s = events.back().offset_s + period_s;  // one loop
  const auto start_steady = steady_clock::now();
  const int64_t start_wall = msg_conversion::wall_clock_ns();
  const size_t frames_per_loop = dataset.frames().size();
  constexpr double kStallThreshold = 0.5;  // of a frame period
  double stall_s = 0;                      // how far the timeline has moved for stalls so far

  msg::DepthFrame frame;
  msg::Range range;
  msg::PoseStamped pose_message;
  range.header().frame_id("sonar");
  range.field_of_view(static_cast<float>(dataset.info().sonar_field_of_view));
  range.min_range(static_cast<float>(dataset.info().sonar_min_range));
  range.max_range(static_cast<float>(dataset.info().sonar_max_range));

  for (int loop = 0; !stopped(); ++loop) {
    for (const Event& e : events) {
      if (stopped()) break;
      double offset_s = (e.offset_s + span_s * loop) / speed + stall_s;
      cv::Mat depth, amplitude;
      if (e.kind == Event::kFrame) {  // decoded before the wait, not after
        depth = dataset.load_depth(e.index);
        amplitude = dataset.load_amplitude(e.index);  // empty when the dataset has none
      }
      if (!sleep_until_or_stopped(start_steady + duration_cast<steady_clock::duration>(duration<double>(offset_s)), stopped)) {
        break;
      }
      // A sensor that stalls does not burst: when a write held us back (Fast DDS's first send to a
      // new process over shared memory can take ~300 ms), the rest of the timeline moves with it
      // instead of being sent at once to catch up, which would make the node drop the burst.
      const double late_s = duration<double>(steady_clock::now() - start_steady).count() - offset_s;
      if (late_s > kStallThreshold * period_s / speed) {
        stall_s += late_s;
        offset_s += late_s;
        ++stats.stalls;
        stats.stalled_s += late_s;
      }
      const int64_t stamp = start_wall + static_cast<int64_t>(offset_s * 1e9);
      if (e.kind == Event::kPose) {
        CameraPose pose = dataset.poses()[e.index];
        pose.stamp_ns = stamp;
        map_messages::fill_pose(pose, "world", ++stats.poses, pose_message);
        if (!outlet->write_pose(pose_message)) ++stats.write_failures;
      } else if (e.kind == Event::kFrame) {
        const uint64_t seq = static_cast<uint64_t>(loop) * frames_per_loop + static_cast<uint64_t>(dataset.frames()[e.index].index);
        msg_conversion::fill_depth_frame(depth, dataset.info().intrinsics, stamp, seq, "tof", frame, amplitude);
        const auto write_start = steady_clock::now();
        const bool written = outlet->write_frame(frame);
        const double write_ms = duration<double, std::milli>(steady_clock::now() - write_start).count();
        if (stats.frames == 0) stats.first_write_ms = write_ms;
        stats.slowest_write_ms = std::max(stats.slowest_write_ms, write_ms);
        if (written) {
          ++stats.frames;
        } else {
          ++stats.write_failures;
        }
        if (options.on_frame_sent) options.on_frame_sent(seq);
      } else {
        range.header().stamp(msg_conversion::to_time(stamp));
        range.header().seq(range.header().seq() + 1);
        range.range(static_cast<float>(dataset.sonar()[e.index].range_m));
        if (outlet->write_range(range)) {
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
