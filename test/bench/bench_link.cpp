// The docs/qos.md link table: loss rate x stream (raw best effort, raw reliable, compressed
// reliable) -> frames received at the ground station, latency p50/p99, node CPU. The node runs as a
// child process (this binary with --node-child) whose UDP goes through Fast DDS's fault injection;
// sensors and a navigation subscriber reach it over shared memory; the ground station over UDP on
// 127.0.0.1 with the same faults (link_rig.hpp). A measuring tool, not a test: it judges nothing.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <atomic>
#include <fstream>
#include <sstream>

#include "glassfuse/components/glass_fusion_component.hpp"
#include "link/link_rig.hpp"
#include "support/spawn.hpp"

namespace glassfuse::link {
namespace {

std::atomic<bool> stop{false};
extern "C" void on_term(int) { stop.store(true); }

int run_node_child(int domain, int loss, int delay_ms) {
  signal(SIGTERM, on_term);
  GlassFusionOptions options;
  options.transport = node_transport(domain, loss, delay_ms);
  options.overrides.push_back({"preset", ParameterValue(std::string("preset1"))});
  GlassFusionComponent node(options);
  while (!stop.load()) std::this_thread::sleep_for(20ms);
  const auto d = node.diagnostics();
  uint64_t dropped = 0;
  for (const auto& [reason, count] : d.dropped) dropped += count;
  std::printf("node: in %llu out %llu remote %llu dropped %llu\n", static_cast<unsigned long long>(d.frames_in),
              static_cast<unsigned long long>(d.frames_out), static_cast<unsigned long long>(d.remote_out),
              static_cast<unsigned long long>(dropped));
  return 0;
}

// utime + stime of a process, in seconds.
double cpu_seconds(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto close = text.rfind(')');
  if (close == std::string::npos) return 0;
  std::istringstream fields(text.substr(close + 2));
  std::string f;
  double utime = 0, stime = 0;
  for (int i = 3; i <= 15 && fields >> f; ++i) {
    if (i == 14) utime = std::stod(f);
    if (i == 15) stime = std::stod(f);
  }
  return (utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

struct Row {
  int loss = 0;
  Stream stream = Stream::kRawBestEffort;
  size_t received = 0;
  int frames = 0;
  double p50 = 0, p99 = 0, cpu = 0, kb_per_frame = 0;
  uint64_t missing = 0;
  std::string node_line;
};

Row measure(const char* self, int domain, int loss, int delay_ms, Stream stream, int frames, double rate_hz,
            const SensorFrames& sensor) {
  Row row;
  row.loss = loss;
  row.stream = stream;
  row.frames = frames;
  const std::string log = "/tmp/bench_link_node_" + std::to_string(getpid()) + ".log";
  const pid_t node = test::spawn_process({self, "--node-child", "--domain", std::to_string(domain), "--loss",
                                          std::to_string(loss), "--delay", std::to_string(delay_ms)},
                                         log);
  if (node < 0) return row;
  {
    Onboard onboard(domain);
    Ground ground(domain, stream, loss, delay_ms);
    if (!onboard.wait_matched(15s) || !ground.wait_matched(15s)) {
      std::fprintf(stderr, "bench_link: peers did not match (loss %d %%)\n", loss);
    }
    std::this_thread::sleep_for(1s);
    onboard.stream(sensor, 10, rate_hz, 1);  // warm-up: buffers, tracks, the first writes
    std::this_thread::sleep_for(1s);
    const size_t warm = ground.received();
    const auto warm_latencies = ground.latencies_ms().size();
    const double cpu_before = cpu_seconds(node);
    const auto start = Clock::now();
    onboard.stream(sensor, frames, rate_hz, 11);  // seqs go on from the warm-up
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    const double cpu_after = cpu_seconds(node);
    const auto until = Clock::now() + 3s;
    while (ground.received() < warm + static_cast<size_t>(frames) && Clock::now() < until) std::this_thread::sleep_for(20ms);
    std::this_thread::sleep_for(300ms);
    auto latencies = ground.latencies_ms();
    latencies.erase(latencies.begin(), latencies.begin() + static_cast<std::ptrdiff_t>(warm_latencies));
    row.received = ground.received() - warm;
    row.p50 = quantile(latencies, 0.5);
    row.p99 = quantile(latencies, 0.99);
    row.cpu = 100.0 * (cpu_after - cpu_before) / wall;
    row.missing = ground.loss().missing;
    row.kb_per_frame = ground.received() ? static_cast<double>(ground.bytes()) / 1024.0 / static_cast<double>(ground.received()) : 0;
  }
  kill(node, SIGTERM);
  waitpid(node, nullptr, 0);
  std::ifstream in(log);
  std::getline(in, row.node_line);
  std::remove(log.c_str());
  return row;
}

int run(int argc, char** argv) {
  CLI::App app{"glassfuse link benchmark: loss x stream -> frames received, latency, node CPU"};
  int domain = 180, frames = 100, delay_ms = 20, loss = 0;
  double rate = 10;
  std::vector<int> losses{0, 10, 30};
  bool node_child = false;
  app.add_option("--domain", domain, "First DDS domain id (one per row)")->capture_default_str();
  app.add_option("--frames", frames, "Frames per row")->capture_default_str();
  app.add_option("--rate", rate, "Frame rate, Hz")->capture_default_str();
  app.add_option("--delay", delay_ms, "One-way delay of each burst, ms")->capture_default_str();
  app.add_option("--losses", losses, "Loss percentages to measure")->capture_default_str();
  app.add_flag("--node-child", node_child, "(internal) run the node with faults until SIGTERM");
  app.add_option("--loss", loss, "(internal, with --node-child) loss percentage");
  CLI11_PARSE(app, argc, argv);
  if (node_child) return run_node_child(domain, loss, delay_ms);

  const SensorFrames sensor = glass_frames(10);
  std::printf("%-6s %-20s %10s %9s %9s %10s %8s %8s  %s\n", "loss", "stream", "received", "p50 ms", "p99 ms", "node CPU",
              "missing", "KB/frame", "node");
  int d = domain;
  for (int l : losses) {
    for (Stream s : {Stream::kRawBestEffort, Stream::kRawReliable, Stream::kCompressed}) {
      const Row r = measure("/proc/self/exe", d++, l, delay_ms, s, frames, rate, sensor);
      std::printf("%4d %% %-20s %4zu/%-5d %9.1f %9.1f %8.1f %% %8llu %8.1f  %s\n", r.loss, stream_name(r.stream),
                  r.received, r.frames, r.p50, r.p99, r.cpu, static_cast<unsigned long long>(r.missing), r.kb_per_frame,
                  r.node_line.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}

}  // namespace
}  // namespace glassfuse::link

int main(int argc, char** argv) { return glassfuse::link::run(argc, argv); }
