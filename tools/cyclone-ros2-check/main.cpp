// cyclone-ros2-check: a ROS 2 camera driver and viewer on Cyclone DDS, as rmw_cyclonedds_cpp puts
// them on the wire, against a `glassfuse node --ros2`. Test-only: it shares no code, IDL or DDS
// implementation with glassfuse. It publishes a synthetic pane (synthetic_pane.hpp) as
// sensor_msgs/Image 16UC1 + CameraInfo + sensor_msgs/Range with sensor-data QoS (best effort,
// volatile, keep last 5), subscribes to the fused depth, glass mask and detections with ROS 2's
// default QoS (reliable, volatile, keep last 10), and checks every frame's answer (output_check.hpp).
// Exit status: 0 every check passed, 1 a check failed, 2 bad arguments, 3 no match or a DDS error.
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "cyclone_entities.hpp"
#include "glassfuse_msgs/msg/GlassDetections_.h"
#include "output_check.hpp"
#include "sensor_msgs/msg/CameraInfo_.h"
#include "sensor_msgs/msg/Image_.h"
#include "sensor_msgs/msg/Range_.h"

namespace cyclone_check {
namespace {

struct Options {
  int domain = 0;
  int frames = 20;
  double rate_hz = 10;
  double match_timeout_s = 10;
  double drain_timeout_s = 5;
  double settle_s = 0.5;
  bool lockstep = false;
  double frame_timeout_s = 3;
  double sync_wait_s = 3.5;
  int expect_glass_from = 1;
  std::string config = CYCLONE_CHECK_DEFAULT_CONFIG;
};

// rclcpp::SensorDataQoS.
void sensor_data_qos(Qos& qos) {
  dds_qset_reliability(qos.q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_durability(qos.q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.q, DDS_HISTORY_KEEP_LAST, 5);
}

// rclcpp's default QoS profile (rmw_qos_profile_default).
void default_qos(Qos& qos) {
  dds_qset_reliability(qos.q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos.q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.q, DDS_HISTORY_KEEP_LAST, 10);
}

std_msgs_msg_dds__Header_ header(int64_t stamp_ns, const char* frame_id) {
  std_msgs_msg_dds__Header_ h{};
  h.stamp_.sec_ = static_cast<int32_t>(stamp_ns / 1000000000LL);
  h.stamp_.nanosec_ = static_cast<uint32_t>(stamp_ns % 1000000000LL);
  h.frame_id_ = const_cast<char*>(frame_id);
  return h;
}

// A calibrated pinhole camera without distortion, as camera_info_manager publishes one.
sensor_msgs_msg_dds__CameraInfo_ camera_info(int64_t stamp_ns, double* no_distortion) {
  sensor_msgs_msg_dds__CameraInfo_ info{};
  info.header_ = header(stamp_ns, "tof");
  info.width_ = Scene::kWidth;
  info.height_ = Scene::kHeight;
  info.distortion_model_ = const_cast<char*>("plumb_bob");
  info.d_._buffer = no_distortion;
  info.d_._length = info.d_._maximum = 5;
  const double k[9] = {Scene::fx(), 0, Scene::cx(), 0, Scene::fy(), Scene::cy(), 0, 0, 1};
  const double r[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  const double p[12] = {Scene::fx(), 0, Scene::cx(), 0, 0, Scene::fy(), Scene::cy(), 0, 0, 0, 1, 0};
  std::copy(k, k + 9, info.k_);
  std::copy(r, r + 9, info.r_);
  std::copy(p, p + 12, info.p_);
  return info;
}

// Takes everything a reader holds (loaned samples) and hands each valid one to `use`.
template <class Message, class Use>
void take_all(dds_entity_t reader, Use&& use) {
  constexpr int kBatch = 4;
  for (;;) {
    void* samples[kBatch] = {nullptr};
    dds_sample_info_t infos[kBatch];
    const dds_return_t n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) return;
    for (int i = 0; i < n; ++i) {
      if (infos[i].valid_data) use(*static_cast<const Message*>(samples[i]));
    }
    dds_return_loan(reader, samples, n);
  }
}

bool matched_writer(dds_entity_t writer) {
  dds_publication_matched_status_t s;
  return dds_get_publication_matched_status(writer, &s) == DDS_RETCODE_OK && s.current_count > 0;
}

bool matched_reader(dds_entity_t reader) {
  dds_subscription_matched_status_t s;
  return dds_get_subscription_matched_status(reader, &s) == DDS_RETCODE_OK && s.current_count > 0;
}

int run(const Options& o) {
  const std::string config = read_file(o.config);
  const Owned domain(checked(dds_create_domain(static_cast<dds_domainid_t>(o.domain), config.c_str()),
                             "cannot create domain " + std::to_string(o.domain) + " from " + o.config));
  const dds_entity_t participant =
      checked(dds_create_participant(static_cast<dds_domainid_t>(o.domain), nullptr, nullptr), "participant");
  auto topic = [&](const dds_topic_descriptor_t* type, const char* name) {
    return checked(dds_create_topic(participant, type, name, nullptr, nullptr), std::string("topic ") + name);
  };
  Qos sensor, viewer;
  sensor_data_qos(sensor);
  default_qos(viewer);
  // ROS 2's DDS names: "rt/" + the ROS topic name. Sensors write with sensor-data QoS, the viewer
  // reads with the default QoS, as rviz2 does.
  auto writer = [&](const dds_topic_descriptor_t* type, const char* name) {
    return checked(dds_create_writer(participant, topic(type, name), sensor.q, nullptr), std::string("writer ") + name);
  };
  auto reader = [&](const dds_topic_descriptor_t* type, const char* name) {
    return checked(dds_create_reader(participant, topic(type, name), viewer.q, nullptr), std::string("reader ") + name);
  };
  const dds_entity_t image_writer = writer(&sensor_msgs_msg_dds__Image__desc, "rt/tof/depth/image_raw");
  const dds_entity_t info_writer = writer(&sensor_msgs_msg_dds__CameraInfo__desc, "rt/tof/depth/camera_info");
  const dds_entity_t range_writer = writer(&sensor_msgs_msg_dds__Range__desc, "rt/sonar/range");
  const dds_entity_t fused_reader = reader(&sensor_msgs_msg_dds__Image__desc, "rt/glassfuse/fused_depth");
  const dds_entity_t mask_reader = reader(&sensor_msgs_msg_dds__Image__desc, "rt/glassfuse/glass_mask");
  const dds_entity_t detections_reader = reader(&glassfuse_msgs_msg_dds__GlassDetections__desc, "rt/glassfuse/detections");

  // Discovery, bounded.
  const auto start = std::chrono::steady_clock::now();
  const auto match_deadline = start + std::chrono::duration<double>(o.match_timeout_s);
  auto all_matched = [&] {
    return matched_writer(image_writer) && matched_writer(info_writer) && matched_writer(range_writer) &&
           matched_reader(fused_reader) && matched_reader(mask_reader) && matched_reader(detections_reader);
  };
  while (!all_matched() && std::chrono::steady_clock::now() < match_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  const double discovery_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  if (!all_matched()) {
    std::fprintf(stderr,
                 "cyclone-ros2-check: no match within %.1f s on domain %d: image %d camera_info %d range %d "
                 "fused_depth %d glass_mask %d detections %d (1 = matched)\n",
                 o.match_timeout_s, o.domain, matched_writer(image_writer), matched_writer(info_writer),
                 matched_writer(range_writer), matched_reader(fused_reader), matched_reader(mask_reader),
                 matched_reader(detections_reader));
    return 3;
  }
  std::printf("matched all six endpoints in %.0f ms on domain %d\n", discovery_ms, o.domain);
  std::fflush(stdout);
  // Our side has matched; give the node's side of each match the same moment before the first frame.
  std::this_thread::sleep_for(std::chrono::duration<double>(o.settle_s));

  const dds_entity_t waitset = checked(dds_create_waitset(participant), "waitset");
  for (const dds_entity_t reader : {fused_reader, mask_reader, detections_reader}) {
    checked(dds_waitset_attach(waitset, checked(dds_create_readcondition(reader, DDS_ANY_STATE), "readcondition"), 0),
            "waitset attach");
  }
  const Scene scene;
  OutputCheck check(scene);
  // Waits for outputs until `until` at most (returns on the first), and takes all there are.
  auto take_some = [&](dds_time_t until) {
    dds_waitset_wait_until(waitset, nullptr, 0, until);
    take_all<sensor_msgs_msg_dds__Image_>(fused_reader, [&](const auto& m) { check.on_fused(m); });
    take_all<sensor_msgs_msg_dds__Image_>(mask_reader, [&](const auto& m) { check.on_mask(m); });
    take_all<glassfuse_msgs_msg_dds__GlassDetections_>(detections_reader, [&](const auto& m) { check.on_detections(m); });
  };
  auto take_until = [&](dds_time_t until) {
    do take_some(until);
    while (dds_time() < until);
  };


  std::vector<uint8_t> depth = scene.depth_16uc1();
  double no_distortion[5] = {0, 0, 0, 0, 0};
  const dds_duration_t period = static_cast<dds_duration_t>(1e9 / o.rate_hz);
  const dds_time_t first_stamp = dds_time();
  dds_duration_t pause = 0;  // the sync wait, shifting the send times (the stamps stay 1/rate apart)
  for (int i = 0; i < o.frames; ++i) {
    const dds_time_t stamp = first_stamp + i * period;
    sensor_msgs_msg_dds__Range_ range{};
    range.header_ = header(stamp, "sonar");
    range.radiation_type_ = sensor_msgs_msg_dds__Range_Constants_ULTRASOUND_;
    range.field_of_view_ = 0.35f;
    range.min_range_ = 0.15f;
    range.max_range_ = 6.45f;
    range.range_ = scene.sonar_m;
    const sensor_msgs_msg_dds__CameraInfo_ info = camera_info(stamp, no_distortion);
    sensor_msgs_msg_dds__Image_ image{};
    image.header_ = header(stamp, "tof");
    image.width_ = Scene::kWidth;
    image.height_ = Scene::kHeight;
    image.encoding_ = const_cast<char*>("16UC1");
    image.is_bigendian_ = 0;
    image.step_ = Scene::kWidth * 2;
    image.data_._buffer = depth.data();
    image.data_._length = image.data_._maximum = static_cast<uint32_t>(depth.size());
    check.sent(i, range.header_.stamp_.sec_, range.header_.stamp_.nanosec_);
    // As a driver: the sonar, then the intrinsics, then the image they describe.
    if (dds_write(range_writer, &range) < 0 || dds_write(info_writer, &info) < 0 || dds_write(image_writer, &image) < 0) {
      std::fprintf(stderr, "cyclone-ros2-check: write of frame %d failed\n", i);
      return 3;
    }
    if (o.lockstep || (i == 0 && o.sync_wait_s > 0)) {
      const dds_time_t give_up = dds_time() + static_cast<dds_duration_t>(o.frame_timeout_s * 1e9);
      while (!check.back(range.header_.stamp_.sec_, range.header_.stamp_.nanosec_) && dds_time() < give_up) {
        take_some(give_up);
      }
    }
    if (i == 0 && o.sync_wait_s > 0) {
      // See --sync-wait: frame 0 is back; the node's writers' periodic heartbeat comes before frame 1.
      const dds_time_t synced = dds_time() + static_cast<dds_duration_t>(o.sync_wait_s * 1e9);
      take_until(synced);
      pause = synced - (first_stamp + period);
    }
    take_until(first_stamp + (i + 1) * period + pause);  // the frame rate
  }
  const auto drain_deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(o.drain_timeout_s);
  while (!check.all_back() && std::chrono::steady_clock::now() < drain_deadline) take_some(dds_time() + DDS_MSECS(50));

  for (const auto& [stamp, f] : check.frames()) {
    std::printf("frame %d stamp %d.%09u: fused %s mask %s detections %s seq %llu panes %u depth %.3f m region %s, "
                "mask %llu px in pane %llu outside, filled off depth %llu, unmasked changed %llu\n",
                f.index, f.sec, f.nanosec, f.fused ? "yes" : "NO", f.mask ? "yes" : "NO", f.detections ? "yes" : "NO",
                static_cast<unsigned long long>(f.seq), f.panes, f.pane_depth_m, f.region_is_pane ? "= pane" : "-",
                static_cast<unsigned long long>(f.mask_in_pane), static_cast<unsigned long long>(f.mask_outside_pane),
                static_cast<unsigned long long>(f.filled_off_pane_depth),
                static_cast<unsigned long long>(f.changed_unmasked));
  }
  const CheckSummary s = check.summary(o.expect_glass_from);
  for (const std::string& e : s.errors) std::printf("error: %s\n", e.c_str());
  std::printf("RESULT passed=%d sent=%d fused=%d mask=%d detections=%d complete=%d unknown_stamps=%d duplicates=%d "
              "bad_format=%d seq_offset=%lld seq_breaks=%d glass_expected=%d glass_found=%d min_mask_in_pane=%llu "
              "max_mask_outside=%llu max_filled_off_depth=%llu max_changed_unmasked=%llu discovery_ms=%.0f "
              "latency_p50_ms=%.1f latency_max_ms=%.1f\n",
              s.passed(), s.sent, s.fused, s.mask, s.detections, s.complete, s.unknown_stamps, s.duplicates,
              s.bad_format, static_cast<long long>(s.seq_offset), s.seq_breaks, s.glass_expected, s.glass_found,
              static_cast<unsigned long long>(s.min_mask_in_pane), static_cast<unsigned long long>(s.max_mask_outside),
              static_cast<unsigned long long>(s.max_filled_off_depth),
              static_cast<unsigned long long>(s.max_changed_unmasked), discovery_ms, s.latency_p50_ms,
              s.latency_max_ms);
  std::fflush(stdout);
  return s.passed() ? 0 : 1;
}

}  // namespace
}  // namespace cyclone_check

// A duration option in seconds within [low, high].
static void seconds_option(CLI::App& app, const char* flag, double& seconds, const std::string& help, double low, double high) {
  app.add_option(flag, seconds, help)->check(CLI::Range(low, high))->capture_default_str();
}

int main(int argc, char** argv) {
  cyclone_check::Options o;
  CLI::App app{
      "A ROS 2 camera driver + viewer on Cyclone DDS (rosidl's DDS types, compiled by Cyclone's idlc) against "
      "`glassfuse node --ros2`: publishes a synthetic glass pane on rt/tof/depth/image_raw, rt/tof/depth/camera_info, "
      "rt/sonar/range (best effort) and checks what comes back on rt/glassfuse/fused_depth, rt/glassfuse/glass_mask, "
      "rt/glassfuse/detections (reliable). Prints one line per frame and a RESULT line; exit 0 when every check "
      "passed, 1 when one failed, 3 when the node's endpoints did not match. Test-only (docs/ros2-cyclone.md).",
      "cyclone-ros2-check"};
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--frames", o.frames, "Frames to send")->check(CLI::Range(1, 100000))->capture_default_str();
  app.add_option("--rate", o.rate_hz, "Frame rate, Hz")->check(CLI::Range(0.1, 100.0))->capture_default_str();
  seconds_option(app, "--match-timeout", o.match_timeout_s,
                 "Seconds to wait for the node's six endpoints", 0.1, 600);
  seconds_option(app, "--drain-timeout", o.drain_timeout_s,
                 "Seconds to wait for the last outputs after the last frame", 0, 600);
  seconds_option(app, "--settle", o.settle_s,
                 "Seconds between matching and the first frame (the node's side of each match)", 0, 60);
  app.add_flag("--lockstep", o.lockstep,
               "Send the next frame only once the last one's three outputs are in (or --frame-timeout passed): "
               "a busy node then never replaces a waiting frame by a newer one, so every frame must come back "
               "however loaded the machine is");
  seconds_option(app, "--frame-timeout", o.frame_timeout_s,
                 "With --lockstep (and for frame 0 with --sync-wait): seconds to wait for one frame's outputs", 0.01, 600);
  seconds_option(app, "--sync-wait", o.sync_wait_s,
                 "Seconds to wait after frame 0 is back before frame 1 (0 = none). Cyclone DDS 0.10 drops a "
                 "heartbeat from a writer it has not discovered yet, and takes the samples that the first heartbeat "
                 "it accepts announces as history a volatile reader skips: a fragmented sample in flight then (the "
                 "node's second fused depth and mask) is lost. Fast DDS repeats the heartbeat every 3 s while a "
                 "sample is unacknowledged, so after frame 0 one comes within 3 s (docs/ros2-cyclone.md)",
                 0, 60);
  app.add_option("--expect-glass-from", o.expect_glass_from,
                 "First frame index that must come back with the pane found (the node confirms a speckle on its "
                 "second sighting)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--config", o.config,
                 "Cyclone DDS XML configuration for the domain (the shipped one: 127.0.0.1 only, no multicast)")
      ->check(CLI::ExistingFile)
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return cyclone_check::run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclone-ros2-check: %s\n", e.what());
    return 3;
  }
}
