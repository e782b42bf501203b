// `glassfuse record DIR`: write the FusedDepth stream as a result folder (docs/dataset.md).
#include <chrono>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "dds_options.hpp"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds_tools/fused_recorder.hpp"
#include "glassfuse/dds_tools/map_recorder.hpp"

namespace glassfuse::cli {

void add_record_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    std::string dir, topic = ComponentParameters{}.fused_topic, map_topic = ComponentParameters{}.map_topic;
    int count = 0;
    double duration_s = 0, idle_s = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("record", "Record the FusedDepth stream into a result folder (fused/, mask/, frames.csv)");
  cmd->add_option("dir", o->dir, "Result folder to write (created)")->required();
  o->dds.add_to(*cmd);
  cmd->add_option("--topic", o->topic, "FusedDepth topic")->capture_default_str();
  cmd->add_option("--map-topic", o->map_topic, "GlassMap topic; the newest map is kept as DIR/map.yaml")
      ->capture_default_str();
  cmd->add_option("--count", o->count, "Stop after this many frames (0 = until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds")->check(CLI::NonNegativeNumber);
  cmd->add_option("--idle", o->idle_s, "Stop when nothing arrived for this many seconds after the first frame")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] {
    dds::Participant participant(o->dds.transport("glassfuse_record"));
    dds_tools::FusedRecorder recorder(participant, o->dds.topic(o->topic), o->dir);
    dds_tools::MapRecorder map_recorder(participant, o->dds.topic(o->map_topic), o->dir);
    install_stop_handler();
    const auto start = std::chrono::steady_clock::now();
    auto last_change = start;
    size_t last_count = 0;
    while (!stop_requested().load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      const size_t n = recorder.recorded();
      if (n != last_count) {
        last_count = n;
        last_change = now;
      }
      if (o->count > 0 && n >= static_cast<size_t>(o->count)) break;
      if (o->duration_s > 0 && now - start >= std::chrono::duration<double>(o->duration_s)) break;
      if (o->idle_s > 0 && n > 0 && now - last_change >= std::chrono::duration<double>(o->idle_s)) break;
    }
    recorder.close();
    std::cout << "recorded " << recorder.recorded() << " frames into " << o->dir << " (" << recorder.refused()
              << " malformed refused); " << map_recorder.received() << " map updates kept as map.yaml\n";
  });
}

}  // namespace glassfuse::cli
