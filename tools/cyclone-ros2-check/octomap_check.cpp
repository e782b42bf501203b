// cyclone-octomap-check: a ROS 2 viewer of the occupancy octree on Cyclone DDS, as rviz2's octomap
// plugin on rmw_cyclonedds_cpp subscribes, against a `glassfuse mapper --ros2`. Test-only: no
// glassfuse code or IDL (rosidl's DDS IDL of octomap_msgs/Octomap, compiled by idlc). It reads
// rt/glassfuse/octomap reliable + transient local (the last map, however late it joins) and prints
// the first message's fields on a RESULT line.
// Exit status: 0 a message was read, 2 bad arguments, 3 no match, no message or a DDS error.
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "cyclone_entities.hpp"
#include "octomap_msgs/msg/Octomap_.h"

namespace cyclone_check {
namespace {

struct OctomapOptions {
  int domain = 0;
  std::string topic = "rt/glassfuse/octomap";
  double match_timeout_s = 10;
  double timeout_s = 10;
  std::string config = CYCLONE_CHECK_DEFAULT_CONFIG;
};

int run_octomap(const OctomapOptions& o) {
  const std::string config = read_file(o.config);
  const Owned domain(checked(dds_create_domain(static_cast<dds_domainid_t>(o.domain), config.c_str()),
                             "cannot create domain " + std::to_string(o.domain) + " from " + o.config));
  const dds_entity_t participant =
      checked(dds_create_participant(static_cast<dds_domainid_t>(o.domain), nullptr, nullptr), "participant");
  const dds_entity_t topic = checked(
      dds_create_topic(participant, &octomap_msgs_msg_dds__Octomap__desc, o.topic.c_str(), nullptr, nullptr), "topic");
  Qos qos;
  dds_qset_reliability(qos.q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos.q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos.q, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t reader = checked(dds_create_reader(participant, topic, qos.q, nullptr), "reader");

  const auto start = std::chrono::steady_clock::now();
  auto matched = [&] {
    dds_subscription_matched_status_t s;
    return dds_get_subscription_matched_status(reader, &s) == DDS_RETCODE_OK && s.current_count > 0;
  };
  while (!matched() && std::chrono::steady_clock::now() - start < std::chrono::duration<double>(o.match_timeout_s)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!matched()) {
    std::fprintf(stderr, "cyclone-octomap-check: no writer of %s within %.1f s on domain %d\n", o.topic.c_str(),
                 o.match_timeout_s, o.domain);
    return 3;
  }
  const dds_entity_t waitset = checked(dds_create_waitset(participant), "waitset");
  checked(dds_waitset_attach(waitset, checked(dds_create_readcondition(reader, DDS_ANY_STATE), "readcondition"), 0),
          "waitset attach");
  const dds_time_t until = dds_time() + static_cast<dds_duration_t>(o.timeout_s * 1e9);
  while (dds_time() < until) {
    dds_waitset_wait_until(waitset, nullptr, 0, until);
    void* samples[1] = {nullptr};
    dds_sample_info_t infos[1];
    const dds_return_t n = dds_take(reader, samples, infos, 1, 1);
    if (n <= 0 || !infos[0].valid_data) {
      if (n > 0) dds_return_loan(reader, samples, n);
      continue;
    }
    const auto& m = *static_cast<const octomap_msgs_msg_dds__Octomap_*>(samples[0]);
    std::printf("RESULT received=1 binary=%d id=%s resolution_um=%lld frame_id=%s stamp_sec=%d data_bytes=%u\n",
                m.binary_ ? 1 : 0, m.id_ ? m.id_ : "", static_cast<long long>(m.resolution_ * 1e6 + 0.5),
                m.header_.frame_id_ ? m.header_.frame_id_ : "", m.header_.stamp_.sec_, m.data_._length);
    dds_return_loan(reader, samples, n);
    return 0;
  }
  std::fprintf(stderr, "cyclone-octomap-check: matched, but no message within %.1f s\n", o.timeout_s);
  return 3;
}

}  // namespace
}  // namespace cyclone_check

int main(int argc, char** argv) {
  cyclone_check::OctomapOptions o;
  CLI::App app{"cyclone-octomap-check (test-only): reads one octomap_msgs/Octomap from `glassfuse mapper --ros2` "
               "on Cyclone DDS and prints its fields"};
  app.add_option("--domain", o.domain, "DDS domain id")->check(CLI::Range(0, 232))->capture_default_str();
  app.add_option("--topic", o.topic, "DDS topic (rt/ + the ROS name)")->capture_default_str();
  app.add_option("--match-timeout", o.match_timeout_s, "Seconds to wait for the mapper's writer")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  app.add_option("--timeout", o.timeout_s, "Seconds to wait for a message once matched")
      ->check(CLI::Range(0.1, 600.0))
      ->capture_default_str();
  app.add_option("--config", o.config, "Cyclone DDS XML configuration")->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    return cyclone_check::run_octomap(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclone-octomap-check: %s\n", e.what());
    return 3;
  }
}
