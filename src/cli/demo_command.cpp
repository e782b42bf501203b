// `glassfuse demo`: one DepthFrame over loopback-only DDS, printed as sent and as received.
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <iostream>
#include <mutex>

#include "DepthFrame.h"
#include "DepthFramePubSubTypes.h"
#include "commands.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"

namespace glassfuse::cli {
namespace {

struct DemoOptions {
  int domain = 42;
};

int run_demo(const DemoOptions& options) {
  using namespace std::chrono_literals;
  dds::TransportOptions transport;
  transport.domain_id = options.domain;
  transport.mode = dds::TransportMode::kLocalhost;
  dds::Participant sender(transport);
  dds::Participant receiver(transport);

  std::mutex mutex;
  std::condition_variable arrived;
  bool done = false;
  msg::DepthFrame received;
  dds::Reader<msg::DepthFrame, msg::DepthFramePubSubType> reader(receiver, "glassfuse/demo_depth", "depth_reader",
                                                                  [&](msg::DepthFrame&& frame) {
                                                                    std::lock_guard<std::mutex> lock(mutex);
                                                                    received = std::move(frame);
                                                                    done = true;
                                                                    arrived.notify_all();
                                                                  });
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> writer(sender, "glassfuse/demo_depth", "depth_writer");
  if (!writer.wait_for_readers(1, 5s) || !reader.wait_for_writers(1, 5s)) {
    std::cerr << "demo: writer and reader did not match within 5 s\n";
    return 1;
  }
  msg::DepthFrame frame;
  frame.header().seq(1);
  frame.header().frame_id("tof");
  frame.width(640);
  frame.height(480);
  frame.encoding("16UC1");
  frame.step(1280);
  std::vector<uint8_t> data(614400);
  for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<uint8_t>(i * 31);
  frame.data(data);
  const auto start = std::chrono::steady_clock::now();
  writer.write(frame);
  std::cout << "sent     DepthFrame seq " << frame.header().seq() << " " << frame.width() << "x" << frame.height()
            << " " << frame.encoding() << " " << frame.data().size() << " B\n";
  std::unique_lock<std::mutex> lock(mutex);
  if (!arrived.wait_for(lock, 5s, [&] { return done; })) {
    std::cerr << "demo: nothing received within 5 s\n";
    return 1;
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  const bool identical = received.data() == data;
  std::cout << "received DepthFrame seq " << received.header().seq() << " " << received.width() << "x"
            << received.height() << " " << received.encoding() << " " << received.data().size() << " B, "
            << (identical ? "byte-identical" : "CORRUPTED") << ", " << ms << " ms\n";
  return identical ? 0 : 1;
}

}  // namespace

void add_demo_command(CLI::App& app) {
  auto options = std::make_shared<DemoOptions>();
  auto* demo = app.add_subcommand("demo", "Round trip of one 640x480 depth frame over loopback DDS");
  demo->add_option("--domain", options->domain, "DDS domain id")->check(CLI::Range(0, 232));
  demo->callback([options] {
    const int rc = run_demo(*options);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace glassfuse::cli
