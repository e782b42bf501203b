// `glassfuse echo`: a ground-station view of the FusedDepth stream, one line per message.
#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <thread>

#include "FusedDepthPubSubTypes.h"
#include "GlassMapPubSubTypes.h"
#include "commands.hpp"
#include "dds_options.hpp"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/dds/participant.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds_tools/fused_subscription.hpp"
#include "ros2_options.hpp"

namespace glassfuse::cli {

void add_echo_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    Ros2Options ros2;
    std::string topic = ComponentParameters{}.fused_topic;
    int count = 0;
    double timeout_s = 0;
    bool reliable = false, compressed = false, quiet_loss = false;
    bool map = false;
    std::string map_topic = ComponentParameters{}.map_topic;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("echo", "Print one line per FusedDepth: seq, detections, sonar, latency");
  o->dds.add_to(*cmd);
  o->ros2.add_to(*cmd, false, true);
  cmd->add_option("--topic", o->topic, "FusedDepth topic")->capture_default_str();
  cmd->add_option("--count", o->count, "Exit after this many messages (0 = until Ctrl-C)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--timeout", o->timeout_s, "Stop when nothing arrives for this many seconds: exit 0 after a stream that ended, 1 if none came (0 = wait forever)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--reliable", o->reliable, "Subscribe RELIABLE (default BEST_EFFORT, as a viewer would)");
  cmd->add_flag("--map", o->map, "Print the GlassMap instead: one line per map, one per pane (--count counts maps)");
  cmd->add_option("--map-topic", o->map_topic, "GlassMap topic (with --map)")->capture_default_str();
  cmd->add_flag("--compressed", o->compressed,
                "The compressed radio-link stream (CompressedFusedDepth, reliable, on " +
                    ComponentParameters{}.compressed_topic + " unless --topic is given)");
  cmd->add_flag("--no-loss-lines", o->quiet_loss, "No once-a-second received/missing/late line");
  cmd->callback([o] {
    const auto ros2 = o->ros2.selected(o->dds.node_namespace);
    const bool default_topic_given = o->topic == ComponentParameters{}.fused_topic;
    if (ros2 && (o->compressed || o->map || o->reliable || !default_topic_given)) {
      throw CLI::ValidationError("echo", "--ros2 reads the ROS 2 output topics (reliable; names by --ros2-fused, "
                                         "--ros2-mask, --ros2-detections); --compressed, --map, --reliable and --topic "
                                         "are for glassfuse's own topics");
    }
    dds::Participant participant(o->dds.transport("glassfuse_echo"));
    std::mutex mutex;
    int received = 0;
    auto last = std::chrono::steady_clock::now();
    std::unique_ptr<dds::Reader<msg::GlassMap, msg::GlassMapPubSubType>> map_reader;
    if (o->map) {
      map_reader = std::make_unique<dds::Reader<msg::GlassMap, msg::GlassMapPubSubType>>(
          participant, o->dds.topic(o->map_topic), "map_reader", [&](msg::GlassMap&& m) {
            std::lock_guard<std::mutex> lock(mutex);
            std::printf("map seq %llu  revision %llu  %zu panes\n", static_cast<unsigned long long>(m.header().seq()),
                        static_cast<unsigned long long>(m.revision()), m.panes().size());
            for (const auto& p : m.panes()) {
              std::printf("  pane %u %s  observations %u  confidence %.2f  normal (%.3f, %.3f, %.3f) offset %.3f m  %zu vertices\n",
                          p.id(), p.confirmed() ? "confirmed" : "tentative", p.observations(), p.confidence(),
                          p.normal()[0], p.normal()[1], p.normal()[2], p.offset(), p.polygon().size());
            }
            std::fflush(stdout);
            ++received;
            last = std::chrono::steady_clock::now();
          });
    }
    const bool default_topic = o->topic == ComponentParameters{}.fused_topic;
    const std::string topic = ros2 ? ros2->fused
                                   : o->dds.topic(o->map                           ? o->map_topic
                                                  : o->compressed && default_topic ? ComponentParameters{}.compressed_topic
                                                                                   : o->topic);
    dds_tools::FusedSubscriptionOptions source{topic, o->compressed, o->reliable};
    source.ros2 = ros2;
    source.node_namespace = o->dds.node_namespace;
    std::unique_ptr<dds_tools::FusedSubscription> reader;
    if (!o->map) {
      reader = std::make_unique<dds_tools::FusedSubscription>(
        participant, source,
        [&](msg::FusedDepth&& f, size_t wire_bytes, const std::string&) {
          const double latency_ms =
              static_cast<double>(msg_conversion::wall_clock_ns() - msg_conversion::to_nanoseconds(f.header().stamp())) * 1e-6;
          std::lock_guard<std::mutex> lock(mutex);
          std::printf("seq %6llu  %ux%u %s  detections %zu", static_cast<unsigned long long>(f.header().seq()), f.width(),
                      f.height(), f.encoding().c_str(), f.detections().size());
          for (const auto& d : f.detections()) {
            std::printf(" [%s %u at (%.0f, %.0f) %.2f m, %u px]", d.source() == 1 ? "map pane" : "track", d.track_id(), d.u(),
                        d.v(), d.depth(), d.filled_pixels());
          }
          if (f.sonar_used()) {
            std::printf("  sonar %.2f m", f.sonar_range());
          } else {
            std::printf("  sonar unused");
          }
          std::printf("  processing %.2f ms  latency %.2f ms  %zu B\n", f.processing_us() * 1e-3, latency_ms, wire_bytes);
          std::fflush(stdout);
          ++received;
          last = std::chrono::steady_clock::now();
        });
    }
    install_stop_handler();
    auto next_loss_line = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    auto summary = [&] {
      if (reader) std::printf("loss on %s: %s\n", topic.c_str(), dds_tools::describe_loss(reader->loss()).c_str());
    };
    while (!stop_requested().load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      std::lock_guard<std::mutex> lock(mutex);
      if (reader && !o->quiet_loss && std::chrono::steady_clock::now() >= next_loss_line) {
        next_loss_line += std::chrono::seconds(1);
        const auto interval = reader->take_loss_interval();
        if (interval.received > 0 || interval.missing != 0) {
          std::printf("loss: %s | %s\n", dds_tools::describe_interval(interval).c_str(),
                      dds_tools::describe_loss(reader->loss()).c_str());
          std::fflush(stdout);
        }
      }
      if (o->count > 0 && received >= o->count) break;
      if (o->timeout_s > 0 && std::chrono::steady_clock::now() - last > std::chrono::duration<double>(o->timeout_s)) {
        // Silence after messages is a stream that ended (a replay done, a node stopped): success.
        // Silence from the start is a missing publisher (wrong domain, topic or transport): failure.
        if (received > 0) {
          std::printf("echo: the stream ended (nothing on '%s' for %.1f s after %d messages)\n", topic.c_str(),
                      o->timeout_s, received);
          break;
        }
        std::fprintf(stderr, "echo: nothing on '%s' for %.1f s (received 0)\n", topic.c_str(), o->timeout_s);
        summary();
        throw CLI::RuntimeError(1);
      }
    }
    summary();
  });
}

}  // namespace glassfuse::cli
