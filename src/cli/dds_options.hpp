#pragma once
// --domain, --localhost, --no-shm, --qos, --profile, --namespace, --keystore and --enclave: shared by every
// subcommand that touches DDS.
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <string>

#include "glassfuse/dds/transport_options.hpp"

namespace glassfuse::cli {

struct DdsOptions {
  int domain = 0;
  bool localhost = false;
  bool no_shm = false;  // with localhost: UDPv4 on 127.0.0.1 only
  std::string qos;
  std::string profile;
  std::string node_namespace;
  std::string keystore, enclave;  // DDS-Security (docs/security.md), with ROS_SECURITY_* as ROS 2 reads them

  void add_to(CLI::App& command);
  // Throws security::SecurityError (naming the file) when security is enforced and an enclave file is bad.
  dds::TransportOptions transport(const std::string& participant_name) const;
  std::string topic(const std::string& name) const;  // with the namespace applied
};

// Set by SIGINT/SIGTERM/SIGHUP/SIGQUIT once install_stop_handler() ran; long-running commands poll it.
std::atomic<bool>& stop_requested();
void install_stop_handler();
// Sleeps until a stop signal arrives or `timeout` passes, without polling; true once a stop was requested.
bool wait_for_stop(std::chrono::milliseconds timeout);

}  // namespace glassfuse::cli
