// `glassfuse demo`: the whole system in one process over loopback DDS. A scenario from the suite is
// simulated, replayed as sensor topics, fused by the GlassFusionComponent, recorded as a ground
// station would, and the recording is scored against ground truth and against an offline run.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "glassfuse/components/glass_fusion_component.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds_tools/dataset_replayer.hpp"
#include "glassfuse/dds_tools/fused_recorder.hpp"
#include "glassfuse/io/safe_paths.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/offline.hpp"
#include "progress.hpp"

namespace glassfuse::cli {

namespace fs = std::filesystem;

namespace {

struct DemoOptions {
  std::string scenario = std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/head_on_clear.yaml";
  std::string out = "results/demo";
  std::string preset = "preset1";
  int domain = 42;
  std::string qos;
  int frames = 0;
  double rate_hz = 0;
  bool ros2 = false;
};

int run_demo(const DemoOptions& o) {
  using namespace std::chrono_literals;
  sim::Scenario scenario = io::load_scenario(o.scenario);
  if (o.frames > 0) scenario.frames = std::min(scenario.frames, o.frames);
  const std::string dataset_dir = (fs::path(o.out) / "dataset").string();
  const std::string recorded_dir = (fs::path(o.out) / "recorded").string();
  const std::string offline_dir = (fs::path(o.out) / "offline").string();
  // "Replaced", but only what glassfuse wrote there (output_rule.hpp), never a user's file.
  io::prepare_output_dir(o.out, {}, /*overwrite=*/true);

  std::printf("1. simulate  %s: %d frames at %.0f Hz -> %s\n", scenario.name.c_str(), scenario.frames, scenario.rate_hz,
              dataset_dir.c_str());
  {
    ProgressBar bar("simulate");
    tools::simulate_to_dataset(scenario, dataset_dir, std::ref(bar));
  }
  const io::Dataset dataset = io::Dataset::open(dataset_dir);

  // Three participants, as three processes would have: sensors, onboard node, ground station.
  dds::TransportOptions transport;
  transport.domain_id = o.domain;
  transport.qos_file = o.qos;
  transport.mode = dds::TransportMode::kLocalhost;
  transport.name = "demo_sensors";
  dds::Participant sensors(transport);
  transport.name = "demo_node";
  dds::Participant onboard(transport);
  transport.name = "demo_ground_station";
  dds::Participant ground(transport);

  GlassFusionOptions node_options;
  node_options.participant = &onboard;
  node_options.overrides.push_back({"preset", ParameterValue(o.preset)});
  if (o.ros2) node_options.ros2 = ros::Ros2Topics{};
  GlassFusionComponent node(node_options);
  const ComponentParameters topics = node.parameters().component;
  dds_tools::FusedSubscriptionOptions source{topics.fused_topic, false, true};
  source.ros2 = node_options.ros2;
  dds_tools::FusedRecorder recorder(ground, source, recorded_dir);
  if (!node.wait_for_peers(0, 1, 5000) || !recorder.wait_for_publisher(5s)) {
    std::fprintf(stderr, "demo: the node and the recorder did not match within 5 s (domain %d)\n", o.domain);
    return 1;
  }
  if (o.ros2) {
    std::printf("2. replay    ROS 2 sensor_msgs Image '%s' + CameraInfo + Range '%s' over loopback DDS (domain %d) -> "
                "node %s (%s)\n",
                node_options.ros2->depth.c_str(), node_options.ros2->range.c_str(), o.domain,
                node.fully_qualified_name().c_str(), o.preset.c_str());
  } else {
    std::printf("2. replay    DepthFrame '%s' + Range '%s' over loopback DDS (domain %d) -> node %s (%s)\n",
                topics.depth_topic.c_str(), topics.range_topic.c_str(), o.domain, node.fully_qualified_name().c_str(),
                o.preset.c_str());
  }
  dds_tools::ReplayOptions replay;
  replay.rate_hz = o.rate_hz;
  replay.ros2 = node_options.ros2;
  const auto replayed = dds_tools::replay_dataset(sensors, dataset, replay);
  if (!replayed.subscriber_matched) {
    std::fprintf(stderr, "demo: the node's depth reader did not match within 5 s\n");
    return 1;
  }
  recorder.wait_for(replayed.frames, 3s);
  recorder.close();
  const DiagnosticsSnapshot d = node.diagnostics();
  std::printf("3. record    %zu FusedDepth of %llu frames sent -> %s\n", recorder.recorded(),
              static_cast<unsigned long long>(replayed.frames), recorded_dir.c_str());
  std::printf("   node      in %llu, out %llu, dropped %llu, rejected %zu kinds, processing p50 %.2f ms p99 %.2f ms\n",
              static_cast<unsigned long long>(d.frames_in), static_cast<unsigned long long>(d.frames_out),
              static_cast<unsigned long long>(d.dropped.count("superseded") ? d.dropped.at("superseded") : 0),
              d.rejected.size(), d.processing_p50_ms, d.processing_p99_ms);

  PipelineParameters params = make_preset(o.preset);
  tools::process_dataset(dataset, offline_dir, params);
  const int differing = tools::differing_masks(recorded_dir, offline_dir);
  std::printf("4. offline   `glassfuse process` on the same dataset: %d of %zu masks differ from the node's\n",
              differing, recorder.recorded());

  const tools::Scores s = tools::evaluate(dataset, recorded_dir, tools::MissingResults::kCountAsEmpty);
  const std::string figure = (fs::path(o.out) / "figure.png").string();
  tools::write_figure(dataset, recorded_dir, figure);
  std::printf("5. evaluate  the node's output against ground truth\n\n");
  std::printf("   %-22s %8s %8s %8s %10s\n", "", "P %", "R %", "mIoU %", "frames");
  std::printf("   %-22s %8.1f %8.1f %8.1f %10d\n", "glassfuse (node)", 100 * s.precision, 100 * s.recall, 100 * s.miou,
              s.frames);
  if (scenario.name == "head_on_clear") {
    std::printf("   %-22s %8.1f %8.1f %8.1f %10s\n", "paper, head-on clear", 92.3, 96.0, 82.5, "-");
  }
  std::printf("\n   glass depth error (median) %.1f mm; frames missing from the recording: %d\n",
              1000 * s.depth_median_error_m, s.missing_frames);
  std::printf("   figure: %s (raw depth | ours | ground truth)\n", figure.c_str());
  std::printf("   whole suite: glassfuse eval   (docs/results.md)\n");
  return differing == 0 && s.missing_frames == 0 ? 0 : 1;
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto o = std::make_shared<DemoOptions>();
  auto* demo = app.add_subcommand("demo", "Simulate a flight, replay it over DDS through the node, record and score it");
  demo->add_option("--scenario", o->scenario, "Scenario file")->check(CLI::ExistingFile);
  demo->add_option("--out", o->out, "Output folder (replaced)")->capture_default_str();
  demo->add_option("--preset", o->preset, "Node preset")->check(CLI::IsMember({"preset1", "preset2", "preset3"}))
      ->capture_default_str();
  demo->add_option("--domain", o->domain, "DDS domain id (localhost only)")->check(CLI::Range(0, 232))->capture_default_str();
  demo->add_option("--qos", o->qos, "Fast DDS XML profile file (default: the shipped config/qos.xml); the demo "
                                    "always stays on this machine (--localhost)")
      ->check(CLI::ExistingFile);
  demo->add_option("--frames", o->frames, "At most this many frames (0 = the scenario's)")->check(CLI::NonNegativeNumber);
  demo->add_option("--rate", o->rate_hz, "Replay rate in Hz (default: as simulated, 10 Hz)")->check(CLI::PositiveNumber);
  demo->add_flag("--ros2", o->ros2, "Over the ROS 2 wire: sensor_msgs in, sensor_msgs + glassfuse_msgs out (docs/ros2.md)");
  demo->callback([o] {
    const int rc = run_demo(*o);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace glassfuse::cli
