#include "dds_options.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <iostream>
#include <thread>

#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/security/pki.hpp"
#include "glassfuse/security/policies.hpp"
#include "glassfuse/security/security_config.hpp"

namespace glassfuse::cli {

void DdsOptions::add_to(CLI::App& command) {
  command.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  auto* localhost_flag = command.add_flag(
      "--localhost", localhost, "This machine only: shared memory and UDPv4 on 127.0.0.1, no multicast, no other interface");
  command.add_flag("--no-shm", no_shm,
                   "With --localhost: UDPv4 on 127.0.0.1 only, no shared memory (for a process that may be killed "
                   "with SIGKILL: see docs/qos.md, \"A process killed with SIGKILL\")")
      ->needs(localhost_flag);
  command.add_option("--qos", qos, "Fast DDS XML profile file (default: the shipped config/qos.xml)")
      ->check(CLI::ExistingFile);
  command.add_option("--profile", profile,
                     "Participant profile in the QoS file, e.g. glassfuse_participant_udp for a ground station "
                     "on another host (default: glassfuse_participant, shared memory + UDP)");
  command.add_option("--namespace", node_namespace, "Namespace prefixed to every topic, e.g. drone1");
  command.add_option("--keystore", keystore,
                     "DDS-Security keystore (glassfuse security create-keystore; default: $ROS_SECURITY_KEYSTORE "
                     "when ROS_SECURITY_ENABLE=true; docs/security.md)");
  command.add_option("--enclave", enclave,
                     "Enclave of the keystore this participant is, e.g. /drone1/onboard "
                     "($ROS_SECURITY_ENCLAVE_OVERRIDE overrides it, as in ROS 2)");
}

dds::TransportOptions DdsOptions::transport(const std::string& participant_name) const {
  dds::TransportOptions t;
  t.domain_id = domain;
  t.qos_file = qos;
  if (!profile.empty()) t.participant_profile = profile;
  if (localhost) {
    t.mode = no_shm ? dds::TransportMode::kUdpLoopbackOnly : dds::TransportMode::kLocalhost;
  } else {
    t.mode = dds::TransportMode::kProfile;
  }
  t.name = participant_name;
  const auto security = security::resolve_security({keystore, enclave});
  t.security = security.files;
  if (t.security.enabled() && domain > security::kMaxSecuredDomain) {
    throw security::SecurityError("--domain " + std::to_string(domain) + ": DDS-Security documents cover domains 0-" +
                                  std::to_string(security::kMaxSecuredDomain) + " (docs/security.md)");
  }
  static std::string said;  // once per process, not once per participant
  if (!security.notice.empty() && security.notice != said) {
    std::cerr << security.notice << "\n";
    said = security.notice;
  }
  return t;
}

std::string DdsOptions::topic(const std::string& name) const { return namespaced_topic(node_namespace, name); }

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
// Written by the handler (write(2) is async-signal-safe), so wait_for_stop() sleeps in poll(2)
// instead of waking every few milliseconds to look at the flag.
int stop_pipe[2] = {-1, -1};

extern "C" void on_stop_signal(int) {
  stop_requested().store(true);
  if (stop_pipe[1] >= 0) {
    const char byte = 1;
    [[maybe_unused]] const ssize_t written = write(stop_pipe[1], &byte, 1);  // full pipe: already woken
  }
}
}  // namespace

void install_stop_handler() {
  if (stop_pipe[0] < 0 && pipe2(stop_pipe, O_NONBLOCK | O_CLOEXEC) != 0) stop_pipe[0] = stop_pipe[1] = -1;
  // SIGHUP: the ssh session of a ground station dropped; SIGQUIT: Ctrl-\. Both close files cleanly.
  for (int signal : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) std::signal(signal, on_stop_signal);
}

bool wait_for_stop(std::chrono::milliseconds timeout) {
  if (stop_requested().load()) return true;
  if (stop_pipe[0] < 0) {  // no handler installed (or no pipe): sleep in slices
    std::this_thread::sleep_for(std::min(timeout, std::chrono::milliseconds(50)));
    return stop_requested().load();
  }
  pollfd fd{stop_pipe[0], POLLIN, 0};
  poll(&fd, 1, static_cast<int>(std::max<int64_t>(0, timeout.count())));  // EINTR: the handler ran
  return stop_requested().load();
}

}  // namespace glassfuse::cli
