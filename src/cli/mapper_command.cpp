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
#include "glassfuse/ros/ros2_topics.hpp"

namespace glassfuse::cli {

void add_mapper_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    std::string params, name = "glassfuse_mapper", save;
    std::vector<std::string> overrides;
    double duration_s = 0;
    bool quiet = false, overwrite = false, ros2 = false;
    MapperRos2Topics ros2_topics;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "mapper", "Live occupancy mapping: FusedDepth + pose in, OctoMap octree (OctomapBinary; with --ros2 also "
      "octomap_msgs/Octomap) out, .bt on exit");
  o->dds.add_to(*cmd);
  cmd->add_option("--params", o->params, "Parameter file, ROS 2 layout, under the node's name or /**")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", o->overrides, "Override one parameter at start, NAME=VALUE (repeatable), e.g. mapper.stride=6");
  cmd->add_option("--name", o->name, "Node name (parameter requests address /NAMESPACE/NAME)")->capture_default_str();
  cmd->add_option("--save", o->save, "Write the octree to this .bt file on exit and on mapper.save (sets mapper.save_path; must not exist, see --overwrite)");
  cmd->add_flag("--overwrite", o->overwrite, "Replace an existing --save file");
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds (0 = until Ctrl-C)");
  cmd->add_flag("--quiet", o->quiet, "No status line every 5 s");
  CLI::Option* ros2 = cmd->add_flag(
      "--ros2", o->ros2,
      "ROS 2 wire: the pose from geometry_msgs/PoseStamped on --ros2-pose (instead of glassfuse/pose), and the "
      "octree also as octomap_msgs/msg/Octomap (binary, id OcTree) on --ros2-octomap (DDS topic rt/ + the ROS "
      "name; rviz2's octomap plugin reads it); FusedDepth stays glassfuse's (node --ros2 writes it too); see "
      "docs/mapping.md");
  cmd->add_option("--ros2-pose", o->ros2_topics.pose, "ROS 2 topic of the camera's geometry_msgs/PoseStamped (with --ros2)")
      ->capture_default_str()
      ->needs(ros2);
  cmd->add_option("--ros2-octomap", o->ros2_topics.octomap, "ROS 2 topic of the octomap_msgs/Octomap (with --ros2)")
      ->capture_default_str()
      ->needs(ros2);
  cmd->callback([o] {
    MapperOptions options;
    options.transport = o->dds.transport("glassfuse_mapper");
    options.node_name = o->name;
    options.node_namespace = o->dds.node_namespace;
    options.parameter_file = o->params;
    if (o->ros2) {
      check_mapper_ros2_topics(o->ros2_topics, o->dds.node_namespace);  // a bad name refused before anything starts
      options.ros2 = o->ros2_topics;
    }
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
              << (o->ros2 ? ros::ros2_dds_topic(o->ros2_topics.pose, o->dds.node_namespace) : mapper.topic(p.pose_topic))
              << " -> " << mapper.topic(p.octomap_topic)
              << (o->ros2 ? " + " + ros::ros2_dds_topic(o->ros2_topics.octomap, o->dds.node_namespace) : std::string())
              << ", " << p.occupancy.resolution_m << " m cells, stride " << p.occupancy.stride << std::endl;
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
    if (o->ros2) {
      std::printf("ROS 2: octomap_msgs/Octomap published %llu, readers now %d\n",
                  static_cast<unsigned long long>(d.ros2_publications), d.ros2_octomap_readers);
    }
    if (!save_path.empty()) std::printf("saved %s (%zu B)\n", save_path.c_str(), saved);
  });
}

}  // namespace glassfuse::cli
