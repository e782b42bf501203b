#include "dds_options.hpp"

#include <csignal>

#include "glassfuse/components/node_parameters.hpp"

namespace glassfuse::cli {

void DdsOptions::add_to(CLI::App& command) {
  command.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  command.add_flag("--localhost", localhost,
                   "This machine only: shared memory and UDPv4 on 127.0.0.1, no multicast, no other interface");
  command.add_option("--qos", qos, "Fast DDS XML profile file (default: the shipped config/qos.xml)")
      ->check(CLI::ExistingFile);
  command.add_option("--profile", profile,
                     "Participant profile in the QoS file, e.g. glassfuse_participant_udp for a ground station "
                     "on another host (default: glassfuse_participant, shared memory + UDP)");
  command.add_option("--namespace", node_namespace, "Namespace prefixed to every topic, e.g. drone1");
}

dds::TransportOptions DdsOptions::transport(const std::string& participant_name) const {
  dds::TransportOptions t;
  t.domain_id = domain;
  t.qos_file = qos;
  if (!profile.empty()) t.participant_profile = profile;
  t.mode = localhost ? dds::TransportMode::kLocalhost : dds::TransportMode::kProfile;
  t.name = participant_name;
  return t;
}

std::string DdsOptions::topic(const std::string& name) const { return namespaced_topic(node_namespace, name); }

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> flag{false};
  return flag;
}

namespace {
extern "C" void on_stop_signal(int) { stop_requested().store(true); }
}  // namespace

void install_stop_handler() {
  // SIGHUP: the ssh session of a ground station dropped; SIGQUIT: Ctrl-\. Both close files cleanly.
  for (int signal : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) std::signal(signal, on_stop_signal);
}

}  // namespace glassfuse::cli
