// The system-level numbers of docs/performance.md, and the one summary table scripts/bench prints:
// DepthFrame written -> FusedDepth received (one process, two processes), the highest rate the
// node sustains without drops, the node's CPU share and peak RSS at 10 Hz, and (from Google
// Benchmark's JSON) the per-frame pipeline cost. A measuring tool, not a test: it judges nothing.
#include <dirent.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <mutex>
#include <optional>
#include <thread>

#include "DepthFramePubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "PoseStampedPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "bench_frames.hpp"
#include "glassfuse/components/glass_fusion_component.hpp"
#include "glassfuse/components/map_messages.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/dds_tools/fused_subscription.hpp"
#include "glassfuse/security/keystore.hpp"
#include "support/spawn.hpp"
#include "support/test_keystore.hpp"

namespace glassfuse::bench {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

dds::TransportOptions localhost(int domain, const char* name) {
  dds::TransportOptions t;
  t.domain_id = domain;
  t.mode = dds::TransportMode::kLocalhost;
  t.name = name;
  return t;
}

// The sensors' and the ground station's side: depth + range writers, a reliable FusedDepth reader
// that records each frame's latency (receive wall time - the stamp written into the frame).
// Under DDS-Security (--only secured): the enclaves of a keystore made for the run.
struct BenchKeystore {
  std::string dir;
  dds::TransportOptions secured(dds::TransportOptions t, const char* enclave) const {
    t.security = security::enclave_files(dir, enclave);
    return t;
  }
};

class Driver {
 public:
  // `with_poses`: also odometry on the pose topic, for the pane map and the mapper. `keystore`: the
  // writers are a sensors enclave and the FusedDepth reader a ground one (no role is both).
  explicit Driver(int domain, bool with_poses = false, const BenchKeystore* keystore = nullptr)
      : with_poses_(with_poses),
        participant_(keystore ? keystore->secured(localhost(domain, "bench_driver"), "/sensors")
                              : localhost(domain, "bench_driver")),
        ground_(keystore ? std::make_unique<dds::Participant>(
                               keystore->secured(localhost(domain, "bench_driver_ground"), "/ground"))
                         : nullptr),
        depth_(participant_, ComponentParameters{}.depth_topic, "depth_writer"),
        range_(participant_, ComponentParameters{}.range_topic, "range_writer"),
        pose_(participant_, ComponentParameters{}.pose_topic, "pose_writer"),
        fused_(ground_ ? *ground_ : participant_, ComponentParameters{}.fused_topic, "fused_reader_reliable",
               [this](msg::FusedDepth&& f) {
          const double ms = static_cast<double>(msg_conversion::wall_clock_ns() - msg_conversion::to_nanoseconds(f.header().stamp())) * 1e-6;
          std::lock_guard<std::mutex> lock(mutex_);
          latencies_.push_back(ms);
          processing_ms_.push_back(f.processing_us() * 1e-3);
        }) {
    const BenchFrame& clear = bench_frames()[0];
    for (size_t i = 0; i < clear.frames.size(); ++i) {
      msg::DepthFrame m;
      msg_conversion::fill_depth_frame(clear.frames[i].depth, clear.frames[i].intrinsics, 0, 0, "tof", m);
      frames_.push_back(std::move(m));
      ranges_.push_back(static_cast<float>(clear.sonar[i].range_m));
    }
  }

  bool wait_matched(std::chrono::milliseconds timeout) {
    const bool ok = depth_.wait_for_readers(1, timeout) && range_.wait_for_readers(1, timeout) &&
                    fused_.wait_for_writers(1, timeout);
    std::this_thread::sleep_for(300ms);  // the other side of each match
    return ok;
  }

  // Sends `count` frames at `rate_hz` (each with a sonar reading), then waits for the stragglers.
  // Returns the latencies of the FusedDepth that came back.
  std::vector<double> run(double rate_hz, int count) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      latencies_.clear();
      processing_ms_.clear();
    }
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / rate_hz));
    auto next = Clock::now();
    msg::Range range;
    range.min_range(0.15f);
    range.max_range(6.45f);
    for (int i = 0; i < count; ++i) {
      std::this_thread::sleep_until(next);
      next += period;
      msg::DepthFrame& frame = frames_[static_cast<size_t>(i) % frames_.size()];
      const int64_t stamp = msg_conversion::wall_clock_ns();
      range.header().stamp(msg_conversion::to_time(stamp));
      range.range(ranges_[static_cast<size_t>(i) % ranges_.size()]);
      range_.write(range);
      if (with_poses_) {  // the camera creeping forwards, 1 mm per frame
        CameraPose pose;
        pose.stamp_ns = stamp;
        pose.position.z() = 1e-3 * static_cast<double>(i % 200);
        map_messages::fill_pose(pose, "world", seq_ + 1, pose_message_);
        pose_.write(pose_message_);
      }
      frame.header().stamp(msg_conversion::to_time(stamp));
      frame.header().seq(++seq_);
      depth_.write(frame);
    }
    std::this_thread::sleep_for(300ms);
    std::lock_guard<std::mutex> lock(mutex_);
    return latencies_;
  }

  // The node's own time per frame (pipeline and map stage, wall), as the last run's frames carry it.
  std::vector<double> processing_ms() {
    std::lock_guard<std::mutex> lock(mutex_);
    return processing_ms_;
  }

 private:
  bool with_poses_;
  dds::Participant participant_;
  std::unique_ptr<dds::Participant> ground_;  // secured runs only
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth_;
  dds::Writer<msg::Range, msg::RangePubSubType> range_;
  dds::Writer<msg::PoseStamped, msg::PoseStampedPubSubType> pose_;
  msg::PoseStamped pose_message_;
  dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType> fused_;
  std::vector<msg::DepthFrame> frames_;
  std::vector<float> ranges_;
  uint64_t seq_ = 0;
  std::mutex mutex_;
  std::vector<double> latencies_;
  std::vector<double> processing_ms_;
};

// The node binary: this build's, or another (--node) to compare two builds under one harness.
std::string node_cli = GLASSFUSE_CLI;

pid_t spawn_node(int domain, const BenchKeystore* keystore = nullptr) {
  std::vector<std::string> args{node_cli, "node", "--localhost", "--domain", std::to_string(domain),
                                "--quiet", "--set", "preset=preset1"};
  if (keystore) args.insert(args.end(), {"--keystore", keystore->dir, "--enclave", "/onboard"});
  return test::spawn_process(args);
}

pid_t spawn_mapper(int domain) {
  return test::spawn_process({node_cli, "mapper", "--localhost", "--domain", std::to_string(domain), "--quiet"});
}

// CPU share (% of one core) of a child over `wall_s`, from getrusage once it has exited on SIGTERM.
double cpu_share_of(pid_t child, double wall_s, double* peak_rss_mb = nullptr) {
  kill(child, SIGTERM);
  int status = 0;
  struct rusage usage {};
  wait4(child, &status, 0, &usage);
  const double cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                       static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec) * 1e-6;
  if (peak_rss_mb != nullptr) *peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  return 100.0 * cpu_s / wall_s;
}

// utime + stime (clock ticks) of /proc/PID/stat or /proc/PID/task/TID/stat, and the thread's name.
struct Ticks {
  std::string name;
  long long ticks = 0;
  long long system = 0;  // of which in the kernel (stime)
};

bool read_ticks(const std::string& stat_path, Ticks& out) {
  std::ifstream in(stat_path);
  std::string line;
  if (!std::getline(in, line)) return false;
  const size_t open = line.find('('), close = line.rfind(')');
  if (open == std::string::npos || close == std::string::npos) return false;
  out.name = line.substr(open + 1, close - open - 1);
  std::istringstream fields(line.substr(close + 2));  // from field 3 (state) on
  std::string field;
  long long utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> field; ++i) {
    if (i == 14) utime = std::stoll(field);
    if (i == 15) stime = std::stoll(field);
  }
  out.ticks = utime + stime;
  out.system = stime;
  return true;
}

// Each live thread of `pid`, by tid.
std::map<int, Ticks> thread_ticks(pid_t pid) {
  std::map<int, Ticks> out;
  const std::string task = "/proc/" + std::to_string(pid) + "/task";
  DIR* dir = opendir(task.c_str());
  if (dir == nullptr) return out;
  while (const dirent* e = readdir(dir)) {
    if (e->d_name[0] == '.') continue;
    Ticks t;
    if (read_ticks(task + "/" + e->d_name + "/stat", t)) out[std::atoi(e->d_name)] = t;
  }
  closedir(dir);
  return out;
}

// The node's CPU over a window of steady streaming (no start-up, no matching, no latency runs),
// as a whole and per thread (our threads are named gf_*; Fast DDS 2.9's carry the process name).
class CpuWindow {
 public:
  explicit CpuWindow(pid_t pid) : pid_(pid), start_(Clock::now()), threads_(thread_ticks(pid)) {
    read_ticks("/proc/" + std::to_string(pid) + "/stat", process_);
  }

  // % of one core since construction; prints the busiest threads to stdout.
  double finish(const char* what) const {
    const double wall_s = std::chrono::duration<double>(Clock::now() - start_).count();
    const double tick = static_cast<double>(sysconf(_SC_CLK_TCK));
    Ticks now;
    read_ticks("/proc/" + std::to_string(pid_) + "/stat", now);
    std::vector<std::pair<double, std::string>> busiest;
    for (const auto& [tid, t] : thread_ticks(pid_)) {
      const auto before = threads_.find(tid);
      const bool known = before != threads_.end();
      const long long d = t.ticks - (known ? before->second.ticks : 0);
      const long long sys = t.system - (known ? before->second.system : 0);
      char share[96];
      // The total is the scheduler's exact run time; Linux splits it into user and kernel by tick
      // samples (250 Hz here), and a 10 Hz frame is phase-locked to the tick: the split is a hint.
      std::snprintf(share, sizeof share, " %.2f (kernel ~%.2f)", 100.0 * static_cast<double>(d) / tick / wall_s,
                    100.0 * static_cast<double>(sys) / tick / wall_s);
      if (d > 0) busiest.push_back({static_cast<double>(d), t.name + " " + std::to_string(tid) + share});
    }
    std::sort(busiest.rbegin(), busiest.rend());
    std::printf("%s: %.1f s window, threads by CPU (%% of one core):", what, wall_s);
    for (size_t i = 0; i < busiest.size() && i < 10; ++i) std::printf(" %s;", busiest[i].second.c_str());
    std::printf("\n");
    return 100.0 * static_cast<double>(now.ticks - process_.ticks) / tick / wall_s;
  }

 private:
  pid_t pid_;
  Clock::time_point start_;
  Ticks process_;
  std::map<int, Ticks> threads_;
};

struct Row {
  std::string metric, measured, target, verdict;
};

std::string fmt(const char* format, double v) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, v);
  return buffer;
}

void add(std::vector<Row>& rows, const std::string& metric, double value, const char* format, const std::string& target,
         bool met) {
  rows.push_back({metric, fmt(format, value), target, target.empty() ? "" : (met ? "met" : "MISSED")});
}

// Median real time (us) of each benchmark in Google Benchmark's JSON, by name.
std::map<std::string, double> pipeline_medians(const std::string& path) {
  std::map<std::string, double> out;
  const YAML::Node root = YAML::LoadFile(path);  // JSON is YAML
  for (const auto& b : root["benchmarks"]) {
    if (b["aggregate_name"] && b["aggregate_name"].as<std::string>() != "median") continue;
    out[b["run_name"].as<std::string>()] = b["real_time"].as<double>();
  }
  return out;
}

int run(int argc, char** argv) {
  CLI::App app{"glassfuse system benchmarks: DDS latency, sustained rate, node CPU and RSS at 10 Hz"};
  int domain = 150, frames = 100, cpu_seconds = 60;
  std::string pipeline_json;
  app.add_option("--domain", domain, "First DDS domain id (uses four)")->capture_default_str();
  app.add_option("--frames", frames, "Frames per latency run at 10 Hz")->capture_default_str();
  app.add_option("--cpu-seconds", cpu_seconds, "Seconds the node is fed at 10 Hz for the CPU share")->capture_default_str();
  app.add_option("--pipeline-json", pipeline_json, "Google Benchmark JSON of bench_pipeline, for the summary table");
  app.add_option("--node", node_cli, "The glassfuse binary to run as the node (another build's, side by side)")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  bool with_compressed = true;
  app.add_flag("!--no-compressed", with_compressed, "Two-process run without the compressed (ground) subscriber");
  std::vector<std::string> only;
  app.add_option("--only", only,
                 "Run only these parts: in-process, two-process, secured (two-process under DDS-Security), mapper "
                 "(default: all)")
      ->check(CLI::IsMember({"in-process", "two-process", "secured", "mapper"}));
  CLI11_PARSE(app, argc, argv);
  auto wanted = [&](const char* part) { return only.empty() || std::find(only.begin(), only.end(), part) != only.end(); };
  std::vector<Row> rows;

  if (!pipeline_json.empty()) {
    const auto m = pipeline_medians(pipeline_json);
    auto get = [&](const std::string& name) { return m.count(name) ? m.at(name) : 0.0; };
    const char* kinds[] = {"clear_glass", "cluttered", "no_glass"};
    for (int k = 0; k < 3; ++k) {
      const double us = get("BM_Pipeline/" + std::to_string(k));
      add(rows, std::string("pipeline p50, ") + kinds[k] + " (ms/frame)", us * 1e-3, "%.2f", "<= 2", us <= 2000);
    }
    const double ours = get("BM_Scoring/0"), reference = get("BM_ScoringFilter2D/0");
    add(rows, "speckle scoring, ours (ms)", ours * 1e-3, "%.3f", "", true);
    add(rows, "speckle scoring, filter2D reference (ms)", reference * 1e-3, "%.3f", "", true);
    add(rows, "scoring speed-up over filter2D (x)", ours > 0 ? reference / ours : 0, "%.1f", ">= 5",
        ours > 0 && reference / ours >= 5);
    add(rows, "paper: QRB5165 core at 10 Hz (ms/frame)", 100.0, "%.0f", "", true);
    const double clear = get("BM_Pipeline/0");
    add(rows, "budget ratio, paper / ours clear glass (x)", clear > 0 ? 100000.0 / clear : 0, "%.0f", ">= 50",
        clear > 0 && 100000.0 / clear >= 50);
  }

  if (wanted("in-process")) {  // One process: driver and component share the process, not the participant.
    GlassFusionOptions options;
    options.transport = localhost(domain, "bench_node");
    options.overrides.push_back({"preset", ParameterValue(std::string("preset1"))});
    GlassFusionComponent node(options);
    Driver driver(domain);
    if (!driver.wait_matched(5s)) {
      std::fprintf(stderr, "bench_system: in-process peers did not match\n");
      return 1;
    }
    driver.run(10, 10);  // warm-up: buffers sized, tracks confirmed, transports primed
    const auto at10 = driver.run(10, frames);
    add(rows, "in-process latency p50 at 10 Hz (ms)", quantile(at10, 0.5), "%.2f", "", true);
    add(rows, "in-process latency p99 at 10 Hz (ms)", quantile(at10, 0.99), "%.2f", "<= 5", quantile(at10, 0.99) <= 5);
    add(rows, "in-process frames lost at 10 Hz", static_cast<double>(frames - static_cast<int>(at10.size())), "%.0f",
        "0", static_cast<int>(at10.size()) == frames);
    // The highest rate at which every frame still comes back.
    double sustained = 0;
    for (double rate : {50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 400.0}) {
      const int n = static_cast<int>(rate * 2);  // two seconds each
      const auto got = driver.run(rate, n);
      if (static_cast<int>(got.size()) < n) break;
      sustained = rate;
    }
    add(rows, "highest rate without drops, in-process (Hz)", sustained, "%.0f", ">= 200", sustained >= 200);
  }

  // Two processes: `glassfuse node` and this one, over shared memory on one host; `keystore`: all
  // of them secured (DDS-Security, docs/security.md), the rows prefixed "secured: ".
  auto two_process = [&](int dom, const BenchKeystore* keystore) -> bool {
    const std::string p = keystore ? "secured: " : "";
    const pid_t node = spawn_node(dom, keystore);
    if (node < 0) {
      std::fprintf(stderr, "bench_system: cannot start %s\n", node_cli.c_str());
      return false;
    }
    std::printf("node process %d (%stwo-process run)\n", static_cast<int>(node), p.c_str());
    std::fflush(stdout);
    double cpu_share = -1, steady_share = -1, peak_rss_mb = -1, remote_kb = 0, processing_p50 = -1;
    size_t remote_frames = 0;
    {
      Driver driver(dom, false, keystore);
      // The ground station: the compressed stream over UDP on 127.0.0.1, as over the radio. With the
      // driver's raw reliable reader that is one raw local and one compressed remote subscriber.
      dds::TransportOptions udp = localhost(dom, "bench_ground");
      udp.mode = dds::TransportMode::kUdpLoopbackOnly;
      if (keystore) udp = keystore->secured(udp, "/ground");
      // --no-compressed: the raw subscriber alone, to see what the compressed stream costs.
      std::optional<dds::Participant> ground;
      std::optional<dds_tools::FusedSubscription> remote;
      std::atomic<size_t> remote_bytes{0}, remote_count{0};
      if (with_compressed) {
        ground.emplace(udp);
        remote.emplace(*ground, dds_tools::FusedSubscriptionOptions{ComponentParameters{}.compressed_topic, true, true},
                       [&](msg::FusedDepth&&, size_t bytes, const std::string&) {
                         remote_bytes.fetch_add(bytes);
                         remote_count.fetch_add(1);
                       });
      }
      // A secured match waits for the handshakes (1-3 s here).
      const auto match_wait = keystore ? 30s : 10s;
      if (!driver.wait_matched(match_wait) || (remote && !remote->wait_for_publisher(match_wait))) {
        std::fprintf(stderr, "bench_system: node process did not match\n");
        test::terminate_then_kill(node);
        return false;
      }
      driver.run(10, 10);  // warm-up, as above
      const auto at10 = driver.run(10, frames);
      add(rows, p + "two-process latency p50 at 10 Hz (ms)", quantile(at10, 0.5), "%.2f", "", true);
      add(rows, p + "two-process latency p99 at 10 Hz (ms)", quantile(at10, 0.99), "%.2f", "", true);
      add(rows, p + "two-process frames lost at 10 Hz", static_cast<double>(frames - static_cast<int>(at10.size())),
          "%.0f", "", true);
      // CPU: the node process alone, fed 10 Hz; getrusage of the child once it has exited. Its
      // whole life, start-up and matching included (~1.5 s added to the wall time): slightly over.
      // Also the streaming window alone, from /proc, which excludes start-up and the latency runs
      // above (about 11 s of frames the whole-life share counts over this window's wall time).
      const auto start = Clock::now();
      const CpuWindow window(node);
      driver.run(10, cpu_seconds * 10);
      steady_share = window.finish(with_compressed ? "node, raw + compressed subscriber" : "node, raw subscriber only");
      processing_p50 = quantile(driver.processing_ms(), 0.5);
      const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
      cpu_share = cpu_share_of(node, wall_s + 1.5, &peak_rss_mb);
      remote_frames = remote_count.load();
      remote_kb = remote_frames ? static_cast<double>(remote_bytes.load()) / 1024.0 / static_cast<double>(remote_frames) : 0;
    }
    add(rows, p + "compressed remote frames received", static_cast<double>(remote_frames), "%.0f", "", true);
    add(rows, p + "compressed frame, clear glass (KB)", remote_kb, "%.1f", "<= 150", remote_kb > 0 && remote_kb <= 150);
    const std::string cpu_target = keystore ? "<= 6" : "<= 5";  // issue 26: secured within 6 % of one core
    add(rows, p + (with_compressed ? "node CPU at 10 Hz, raw + compressed subscriber (%)" : "node CPU at 10 Hz, raw subscriber only (%)"),
        steady_share, "%.1f", cpu_target,
        steady_share >= 0 && steady_share <= (keystore ? 6 : 5));
    add(rows, p + "  the same, whole life over the window (%)", cpu_share, "%.1f", "", true);
    add(rows, p + "node processing p50 at 10 Hz (ms, wall)", processing_p50, "%.2f", "", true);
    add(rows, p + "node peak RSS (MiB)", peak_rss_mb, "%.0f", "", true);
    return true;
  };
  if (wanted("two-process") && !two_process(domain + 1, nullptr)) return 1;
  if (wanted("secured")) {
    // A keystore of the run's own: onboard for the node, sensors and ground for the peers.
    const BenchKeystore keystore{test::make_test_keystore("/tmp", "glassfuse_bench_keystore", test::node_sensors_ground())};
    const bool ok = two_process(domain + 3, &keystore);
    std::filesystem::remove_all(keystore.dir);
    if (!ok) return 1;
  }

  if (wanted("mapper")) {  // The live mapper: `glassfuse node` and `glassfuse mapper` processes, fed 10 Hz with poses.
    // Its own run, so the mapper's subscription does not count in the node's CPU above.
    const pid_t node = spawn_node(domain + 2);
    const pid_t mapper = spawn_mapper(domain + 2);
    if (node < 0 || mapper < 0) {
      std::fprintf(stderr, "bench_system: cannot start %s\n", node_cli.c_str());
      return 1;
    }
    Driver driver(domain + 2, true);
    if (!driver.wait_matched(10s)) {
      std::fprintf(stderr, "bench_system: node process did not match\n");
      test::terminate_then_kill(node);
      test::terminate_then_kill(mapper);
      return 1;
    }
    std::this_thread::sleep_for(1s);  // the mapper's FusedDepth and pose matches
    const auto start = Clock::now();
    driver.run(10, cpu_seconds * 10);
    const double wall_s = std::chrono::duration<double>(Clock::now() - start).count();
    const double mapper_share = cpu_share_of(mapper, wall_s + 2.5);
    cpu_share_of(node, wall_s + 2.5);
    add(rows, "mapper CPU at 10 Hz, 5 cm, defaults (%)", mapper_share, "%.1f", "", true);
  }

  std::printf("\n%-58s %10s %8s %7s\n", "metric", "measured", "target", "");
  for (const auto& r : rows) std::printf("%-58s %10s %8s %7s\n", r.metric.c_str(), r.measured.c_str(), r.target.c_str(), r.verdict.c_str());
  return 0;
}

}  // namespace
}  // namespace glassfuse::bench

int main(int argc, char** argv) { return glassfuse::bench::run(argc, argv); }
