// `glassfuse node`: the onboard GlassFusionComponent, until SIGINT/SIGTERM.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "counters_text.hpp"
#include "dds_options.hpp"
#include "glassfuse/components/glass_fusion_component.hpp"
#include "glassfuse/io/parameter_file.hpp"
#include "ros2_options.hpp"

namespace glassfuse::cli {

void add_node_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    Ros2Options ros2;
    std::string params, name = "glassfuse", prior_map;
    std::vector<std::string> overrides;
    double duration_s = 0;
    bool quiet = false, publish_inline = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("node", "Run the onboard glass-fusion component: DepthFrame + Range in, FusedDepth out");
  o->dds.add_to(*cmd);
  o->ros2.add_to(*cmd, true, true);
  cmd->add_option("--params", o->params, "Parameter file, ROS 2 layout (e.g. config/presets/preset2.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", o->overrides, "Override one parameter at start, NAME=VALUE (repeatable)");
  cmd->add_option("--prior-map", o->prior_map,
                  "Start the pane map from this map.yaml of an earlier flight (sets map.prior_file; a bad file "
                  "refuses the start, docs/map.md)");
  cmd->add_option("--name", o->name, "Node name (parameter requests address /NAMESPACE/NAME)")->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds (0 = until Ctrl-C)");
  cmd->add_flag("--quiet", o->quiet, "No status line every 5 s");
  cmd->add_flag("--publish-inline", o->publish_inline,
                "Write FusedDepth on the pipeline's worker instead of the publisher thread (for measuring the "
                "two, docs/qos.md; with an ASYNCHRONOUS fused_writer profile via --qos this is Fast DDS's "
                "asynchronous publishing)");
  cmd->callback([o] {
    GlassFusionOptions options;
    options.transport = o->dds.transport("glassfuse_node");
    options.node_name = o->name;
    options.node_namespace = o->dds.node_namespace;
    options.parameter_file = o->params;
    options.publisher_thread = !o->publish_inline;
    options.ros2 = o->ros2.selected(o->dds.node_namespace);
    for (const auto& text : o->overrides) options.overrides.push_back(io::parse_assignment(text));
    if (!o->prior_map.empty()) options.overrides.push_back({"map.prior_file", o->prior_map});
    install_stop_handler();
    GlassFusionComponent node(options);
    const auto p = node.parameters();
    std::cout << "node " << node.fully_qualified_name() << " on domain " << o->dds.domain
              << (o->dds.localhost ? " (localhost only)" : "") << ": ";
    if (const auto& t = options.ros2) {
      const auto dds = [&](const std::string& name) { return ros::ros2_dds_topic(name, options.node_namespace); };
      std::cout << "ROS 2 (DDS topics) " << dds(t->depth) << " + " << dds(t->camera_info)
                << (t->amplitude.empty() ? "" : " + " + dds(t->amplitude) + " (amplitude)") << " + " << dds(t->range)
                << " -> " << dds(t->fused) << ", " << dds(t->mask) << ", " << dds(t->detections);
    } else {
      std::cout << node.topic(p.component.depth_topic) << " + " << node.topic(p.component.range_topic) << " -> "
                << node.topic(p.component.fused_topic);
    }
    std::cout << ", preset " << p.pipeline.preset;
    // What was applied on top of the preset, in order: which file a value came from is the first question.
    if (!o->params.empty()) std::cout << ", parameters from " << o->params;
    for (const auto& text : o->overrides) std::cout << ", --set " << text;
    if (!p.pipeline.map.prior_file.empty()) std::cout << ", prior map " << p.pipeline.map.prior_file;
    std::cout << std::endl;
    const auto start = std::chrono::steady_clock::now();
    auto last_status = start;
    const auto end = start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(o->duration_s));
    while (!stop_requested().load()) {
      // Asleep until the next status line or the end (at most 1 s): no wake-ups in between.
      auto next = std::chrono::steady_clock::now() + std::chrono::seconds(1);
      if (o->duration_s > 0) next = std::min(next, end);
      if (!o->quiet) next = std::min(next, last_status + std::chrono::seconds(5));
      if (wait_for_stop(std::chrono::ceil<std::chrono::milliseconds>(next - std::chrono::steady_clock::now()))) break;
      const auto now = std::chrono::steady_clock::now();
      if (o->duration_s > 0 && now >= end) break;
      if (!o->quiet && now - last_status >= std::chrono::seconds(5)) {
        last_status = now;
        const auto d = node.diagnostics();
        std::printf("in %llu out %llu dropped [%s] rejected [%s] p50 %.2f ms p99 %.2f ms\n",
                    static_cast<unsigned long long>(d.frames_in), static_cast<unsigned long long>(d.frames_out),
                    counters(d.dropped).c_str(), counters(d.rejected).c_str(), d.processing_p50_ms, d.processing_p99_ms);
        std::fflush(stdout);
      }
    }
    const auto d = node.diagnostics();
    std::printf("stopped: in %llu out %llu dropped [%s] rejected [%s] conditions [%s] deadline misses %llu\n",
                static_cast<unsigned long long>(d.frames_in), static_cast<unsigned long long>(d.frames_out),
                counters(d.dropped).c_str(), counters(d.rejected).c_str(), counters(d.conditions).c_str(),
                static_cast<unsigned long long>(d.deadline_misses));
    std::printf("links: remote out %llu (%llu B) readers [%s]\n", static_cast<unsigned long long>(d.remote_out),
                static_cast<unsigned long long>(d.remote_bytes), counters(d.readers).c_str());
  });
}

}  // namespace glassfuse::cli
