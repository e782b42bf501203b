// `glassfuse record DIR`: write the FusedDepth stream as a result folder (docs/dataset.md).
#include <chrono>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "dds_options.hpp"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds_tools/fused_recorder.hpp"
#include "glassfuse/io/safe_paths.hpp"

namespace glassfuse::cli {

void add_record_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    std::string dir, topic = ComponentParameters{}.fused_topic;
    int count = 0;
    double duration_s = 0, idle_s = 0;
    bool overwrite = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("record", "Record the FusedDepth stream into a result folder (fused/, mask/, frames.csv)");
  cmd->add_option("dir", o->dir, "Result folder to write (created; must be new or empty, see --overwrite)")->required();
  add_overwrite_flag(*cmd, o->overwrite);
  o->dds.add_to(*cmd);
  cmd->add_option("--topic", o->topic, "FusedDepth topic")->capture_default_str();
  cmd->add_option("--count", o->count, "Stop after this many frames (0 = until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds")->check(CLI::NonNegativeNumber);
  cmd->add_option("--idle", o->idle_s, "Stop when nothing arrived for this many seconds after the first frame")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] {
    install_stop_handler();  // before anything exists: a signal during start-up must not kill us
    io::prepare_output_dir(o->dir, {}, o->overwrite);
    dds::Participant participant(o->dds.transport("glassfuse_record"));
    dds_tools::FusedRecorder recorder(participant, o->dds.topic(o->topic), o->dir);
    std::cout << "recording into " << o->dir << " (Ctrl-C to stop)" << std::endl;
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
              << " malformed refused; " << recorder.runs() << ")\n";
  });
}

}  // namespace glassfuse::cli
