// `glassfuse record DIR`: write the FusedDepth stream as a result folder (docs/dataset.md).
#include <chrono>
#include <iostream>
#include <thread>

#include "commands.hpp"
#include "dds_options.hpp"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds_tools/fused_recorder.hpp"

namespace glassfuse::cli {

void add_record_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    std::string dir, topic = ComponentParameters{}.fused_topic;
    int count = 0;
    double duration_s = 0, idle_s = 0;
    bool compressed = false, quiet_loss = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("record", "Record the FusedDepth stream into a result folder (fused/, mask/, frames.csv)");
  cmd->add_option("dir", o->dir, "Result folder to write (created)")->required();
  o->dds.add_to(*cmd);
  cmd->add_option("--topic", o->topic, "FusedDepth topic (with --compressed: the compressed topic)")->capture_default_str();
  cmd->add_flag("--compressed", o->compressed,
                "Record the compressed radio-link stream (CompressedFusedDepth on " +
                    ComponentParameters{}.compressed_topic + " unless --topic is given)");
  cmd->add_flag("--no-loss-lines", o->quiet_loss, "No once-a-second received/missing/late line while recording");
  cmd->add_option("--count", o->count, "Stop after this many frames (0 = until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds")->check(CLI::NonNegativeNumber);
  cmd->add_option("--idle", o->idle_s, "Stop when nothing arrived for this many seconds after the first frame")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] {
    dds::Participant participant(o->dds.transport("glassfuse_record"));
    const bool default_topic = o->topic == ComponentParameters{}.fused_topic;
    const std::string topic = o->compressed && default_topic ? ComponentParameters{}.compressed_topic : o->topic;
    dds_tools::FusedRecorder recorder(participant, o->dds.topic(topic), o->dir, true, o->compressed);
    install_stop_handler();
    const auto start = std::chrono::steady_clock::now();
    auto last_change = start;
    auto next_loss_line = start + std::chrono::seconds(1);
    size_t last_count = 0;
    while (!stop_requested().load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      const auto now = std::chrono::steady_clock::now();
      const size_t n = recorder.recorded();
      if (!o->quiet_loss && now >= next_loss_line) {
        next_loss_line += std::chrono::seconds(1);
        const auto interval = recorder.take_loss_interval();
        if (interval.received > 0 || interval.missing != 0) {
          std::cout << "loss: " << dds_tools::describe_interval(interval) << " | "
                    << dds_tools::describe_loss(recorder.loss()) << std::endl;
        }
      }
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
              << " malformed refused)\n"
              << "loss on " << o->dds.topic(topic) << ": " << dds_tools::describe_loss(recorder.loss()) << "\n";
  });
}

}  // namespace glassfuse::cli
