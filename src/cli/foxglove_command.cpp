// `glassfuse foxglove`: the ground station's Foxglove WebSocket bridge (docs/foxglove.md).
#include <chrono>
#include <cstdio>
#include <memory>

#include "commands.hpp"
#include "dds_options.hpp"
#include "glassfuse/dds_tools/foxglove_bridge.hpp"

namespace glassfuse::cli {

void add_foxglove_command(CLI::App& app) {
  struct Options {
    DdsOptions dds;
    std::string address = "127.0.0.1";
    int port = 8765;
    bool raw = false;
    std::string node = "/glassfuse";
    double parameter_timeout_s = 3;
    size_t queue_messages = foxglove::SendQueueLimits{}.data_messages;
    double duration_s = 0;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "foxglove", "Serve the node's output to Foxglove / Lichtblick over the Foxglove WebSocket protocol");
  o->dds.add_to(*cmd);
  cmd->add_option("--address", o->address, "Address to listen on (0.0.0.0: every interface)")->capture_default_str();
  cmd->add_option("--port", o->port, "TCP port (0: any free one, printed)")->check(CLI::Range(0, 65535))->capture_default_str();
  cmd->add_flag("--raw", o->raw, "Subscribe to the raw FusedDepth topic (best effort) instead of the compressed one");
  cmd->add_option("--node", o->node, "The node whose parameters the parameters capability serves")->capture_default_str();
  cmd->add_option("--parameter-timeout", o->parameter_timeout_s, "Seconds to wait for the node's parameter replies")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--queue", o->queue_messages, "Messages queued per client before the oldest is dropped")
      ->check(CLI::Range(size_t{1}, size_t{100000}))
      ->capture_default_str();
  cmd->add_option("--duration", o->duration_s, "Stop after this many seconds (0: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([o] {
    foxglove::ServerOptions server;
    server.address = o->address;
    server.port = static_cast<uint16_t>(o->port);
    server.name = "glassfuse foxglove bridge";
    server.queue.data_messages = o->queue_messages;
    server.metadata = {{"domain", std::to_string(o->dds.domain)}, {"stream", o->raw ? "raw" : "compressed"}};
    dds_tools::FoxgloveBridgeOptions bridge_options;
    bridge_options.transport = o->dds.transport("glassfuse_foxglove");
    bridge_options.raw = o->raw;
    bridge_options.node = o->node;
    bridge_options.node_namespace = o->dds.node_namespace;
    bridge_options.parameter_timeout = std::chrono::milliseconds(static_cast<int>(o->parameter_timeout_s * 1000));
    std::unique_ptr<dds_tools::FoxgloveBridge> bridge;
    try {
      bridge = std::make_unique<dds_tools::FoxgloveBridge>(server, bridge_options);
    } catch (const foxglove::ServerError& e) {
      std::fprintf(stderr, "foxglove: %s\n", e.what());
      throw CLI::RuntimeError(1);
    }
    std::printf("foxglove: serving ws://%s:%u (domain %d, %s stream)\n", o->address.c_str(), bridge->port(),
                o->dds.domain, o->raw ? "raw" : "compressed");
    std::fflush(stdout);
    install_stop_handler();
    // The bridge's worker publishes its status once a second; this thread only waits.
    const auto start = std::chrono::steady_clock::now();
    while (!wait_for_stop(std::chrono::milliseconds(200))) {
      if (o->duration_s > 0 && std::chrono::steady_clock::now() - start > std::chrono::duration<double>(o->duration_s)) break;
    }
    const auto c = bridge->counts();
    std::printf("foxglove: %llu frames from DDS (%s), %llu superseded, %llu other samples dropped, %llu clients, "
                "%llu messages dropped for slow clients, %llu bad client requests\n",
                static_cast<unsigned long long>(c.frames), dds_tools::describe_loss(c.loss).c_str(),
                static_cast<unsigned long long>(c.superseded), static_cast<unsigned long long>(c.queue_dropped),
                static_cast<unsigned long long>(c.server.clients_connected),
                static_cast<unsigned long long>(c.server.dropped),
                static_cast<unsigned long long>(c.server.bad_requests));
  });
}

}  // namespace glassfuse::cli
