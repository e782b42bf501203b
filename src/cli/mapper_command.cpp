// `glassfuse mapper`: live occupancy mapping (MapperComponent) until SIGINT/SIGTERM or --duration;
// writes --save FILE.bt on exit (and on `glassfuse param set --node /glassfuse_mapper mapper.save true`).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "counters_text.hpp"
#include "dds_options.hpp"
#include "glassfuse/components/mapper_component.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/io/parameter_file.hpp"

namespace glassfuse::cli {

void add_mapper_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    std::string params, name = "glassfuse_mapper", save;
    std::vector<std::string> overrides;
    double duration_s = 0;
    bool quiet = false, overwrite = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "mapper", "Live occupancy mapping: FusedDepth + pose in, OctoMap octree (OctomapBinary) out, .bt on exit");
  o->dds.add_to(*cmd);
  cmd->add_option("--params", o->params, "Parameter file, ROS 2 layout, under the node's name or /**")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", o->overrides, "Override one parameter at start, NAME=VALUE (repeatable), e.g. mapper.stride=6");
  cmd->add_option("--name", o->name, "Node name (parameter requests address /NAMESPACE/NAME)")->capture_default_str();
  cmd->add_option("--save", o->save, "Write the octree to this .bt file on exit and on mapper.save (sets mapper.save_path; must not exist, see --overwrite)");
  cmd->add_flag("--overwrite", o->overwrite, "Replace an existing --save file");
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds (0 = until Ctrl-C)");
  cmd->add_flag("--quiet", o->quiet, "No status line every 5 s");
  cmd->callback([o] {
    MapperOptions options;
    options.transport = o->dds.transport("glassfuse_mapper");
    options.node_name = o->name;
    options.node_namespace = o->dds.node_namespace;
    options.parameter_file = o->params;
    for (const auto& text : o->overrides) options.overrides.push_back(io::parse_assignment(text));
    if (!o->save.empty()) {
      io::check_output_file(o->save, {o->params}, o->overwrite);
      options.overrides.push_back({"mapper.save_path", o->save});
    }
    install_stop_handler();
    MapperComponent mapper(options);
    const auto p = mapper.parameters();
    std::cout << "mapper " << mapper.fully_qualified_name() << " on domain " << o->dds.domain
              << (o->dds.localhost ? " (localhost only)" : "") << ": " << mapper.topic(p.fused_topic) << " + "
              << mapper.topic(p.pose_topic) << " -> " << mapper.topic(p.octomap_topic) << ", "
              << p.occupancy.resolution_m << " m cells, stride " << p.occupancy.stride << std::endl;
    const auto start = std::chrono::steady_clock::now();
    auto last_status = start;
    while (!stop_requested().load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const auto now = std::chrono::steady_clock::now();
      if (o->duration_s > 0 && now - start >= std::chrono::duration<double>(o->duration_s)) break;
      if (!o->quiet && now - last_status >= std::chrono::seconds(5)) {
        last_status = now;
        const auto d = mapper.diagnostics();
        std::printf("in %llu integrated %llu dropped [%s] cells %llu p50 %.2f ms p99 %.2f ms\n",
                    static_cast<unsigned long long>(d.frames_in), static_cast<unsigned long long>(d.frames_integrated),
                    counters(d.dropped).c_str(), static_cast<unsigned long long>(d.occupied_cells), d.integrate_p50_ms,
                    d.integrate_p99_ms);
        std::fflush(stdout);
      }
    }
    const std::string save_path = mapper.parameters().save_path;  // param set may have changed it
    size_t saved = 0;
    if (!save_path.empty()) saved = mapper.save(save_path);
    const auto d = mapper.diagnostics();
    std::printf("stopped: in %llu integrated %llu dropped [%s] rejected [%s] occupied cells %llu published %llu "
                "integrate p50 %.2f ms p99 %.2f ms\n",
                static_cast<unsigned long long>(d.frames_in), static_cast<unsigned long long>(d.frames_integrated),
                counters(d.dropped).c_str(), counters(d.rejected).c_str(),
                static_cast<unsigned long long>(d.occupied_cells), static_cast<unsigned long long>(d.publications),
                d.integrate_p50_ms, d.integrate_p99_ms);
    if (!save_path.empty()) std::printf("saved %s (%zu B)\n", save_path.c_str(), saved);
  });
}

}  // namespace glassfuse::cli
