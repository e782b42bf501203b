// cyclone-secure-check: a ground station on Cyclone DDS with its DDS-Security plugins (Debian's
// libddsc0debian: libdds_security_auth, _ac, _crypto), subscribing glassfuse's compressed radio
// stream from a secured node (docs/security.md). Test-only: it shares no code with glassfuse but the
// IDL (compiled by Cyclone's idlc), so it checks that what `glassfuse security` makes is standard
// DDS-Security a second vendor accepts. Without --keystore it is an unauthenticated participant.
// Prints "matched M received N"; exit 0 when N >= --frames, 1 fewer, 2 bad arguments, 3 a DDS error.
#include <dds/dds.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <string>

#include "CompressedFusedDepth.h"
#include "cyclone_entities.hpp"

namespace cyclone_check {
namespace {

struct Options {
  int domain = 0;
  std::string keystore, enclave;
  int frames = 3;
  double seconds = 20;
  std::string config = CYCLONE_CHECK_DEFAULT_CONFIG;
  std::string plugins = CYCLONE_SECURITY_PLUGIN_DIR;
};

std::string uri(const std::filesystem::path& p) { return "file:" + std::filesystem::absolute(p).string(); }

// The base configuration with a <Security> section for the enclave (Cyclone DDS 0.10's names).
std::string secured_config(const Options& o) {
  std::string config = read_file(o.config);
  if (o.keystore.empty()) return config;
  std::string name = o.enclave;
  while (!name.empty() && name.front() == '/') name.erase(name.begin());
  const std::filesystem::path dir = std::filesystem::path(o.keystore) / "enclaves" / name;
  auto library = [&o](const char* plugin, const char* init, const char* finalize) {
    return std::string("<Library path=\"") + o.plugins + "/libdds_security_" + plugin + ".so\" initFunction=\"" + init +
           "\" finalizeFunction=\"" + finalize + "\"/>";
  };
  const std::string security =
      "<Security><Authentication>" + library("auth", "init_authentication", "finalize_authentication") +
      "<IdentityCertificate>" + uri(dir / "cert.pem") + "</IdentityCertificate><IdentityCA>" +
      uri(dir / "identity_ca.cert.pem") + "</IdentityCA><PrivateKey>" + uri(dir / "key.pem") +
      "</PrivateKey></Authentication><AccessControl>" +
      library("ac", "init_access_control", "finalize_access_control") + "<Governance>" + uri(dir / "governance.p7s") +
      "</Governance><PermissionsCA>" + uri(dir / "permissions_ca.cert.pem") + "</PermissionsCA><Permissions>" +
      uri(dir / "permissions.p7s") + "</Permissions></AccessControl><Cryptographic>" +
      library("crypto", "init_crypto", "finalize_crypto") + "</Cryptographic></Security>";
  const auto at = config.rfind("</Domain>");
  if (at == std::string::npos) throw DdsError(o.config + ": no </Domain> to add <Security> to");
  return config.insert(at, security);
}

int run(const Options& o) {
  const std::string config = secured_config(o);
  const Owned domain(checked(dds_create_domain(static_cast<dds_domainid_t>(o.domain), config.c_str()),
                             "cannot create domain " + std::to_string(o.domain)));
  const dds_entity_t participant =
      checked(dds_create_participant(static_cast<dds_domainid_t>(o.domain), nullptr, nullptr), "participant");
  const dds_entity_t topic = checked(dds_create_topic(participant, &glassfuse_msg_CompressedFusedDepth_desc,
                                                      "glassfuse/fused_depth/compressed", nullptr, nullptr),
                                     "topic");
  Qos qos;  // fused_compressed_reader of config/qos.xml
  dds_qset_reliability(qos.q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(qos.q, DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos.q, DDS_HISTORY_KEEP_LAST, 10);
  const dds_entity_t reader = checked(dds_create_reader(participant, topic, qos.q, nullptr), "reader");
  const dds_entity_t waitset = checked(dds_create_waitset(participant), "waitset");
  checked(dds_waitset_attach(waitset, checked(dds_create_readcondition(reader, DDS_ANY_STATE), "readcondition"), 0),
          "waitset attach");
  const dds_time_t until = dds_time() + static_cast<dds_duration_t>(o.seconds * 1e9);
  int received = 0;
  uint32_t matched = 0;
  while (received < o.frames && dds_time() < until) {
    dds_waitset_wait_until(waitset, nullptr, 0, until);
    void* samples[4] = {nullptr};
    dds_sample_info_t infos[4];
    for (dds_return_t n; (n = dds_take(reader, samples, infos, 4, 4)) > 0;) {
      for (int i = 0; i < n; ++i) {
        const auto* m = static_cast<const glassfuse_msg_CompressedFusedDepth*>(samples[i]);
        if (infos[i].valid_data && m->width == 640 && m->depth._length > 0) ++received;
      }
      dds_return_loan(reader, samples, n);
    }
    dds_subscription_matched_status_t s;
    if (dds_get_subscription_matched_status(reader, &s) == DDS_RETCODE_OK) matched = std::max(matched, s.total_count);
  }
  std::printf("cyclone-secure-check: %s, matched %u received %d\n",
              o.keystore.empty() ? "unauthenticated" : ("enclave " + o.enclave).c_str(), matched, received);
  return received >= o.frames ? 0 : 1;
}

}  // namespace
}  // namespace cyclone_check

int main(int argc, char** argv) {
  cyclone_check::Options o;
  CLI::App app{"Cyclone DDS ground station with DDS-Security: counts compressed frames from a secured glassfuse node"};
  app.add_option("--domain", o.domain, "DDS domain id")->required();
  auto* keystore = app.add_option("--keystore", o.keystore, "Keystore (glassfuse security create-keystore); none: unauthenticated");
  app.add_option("--enclave", o.enclave, "Enclave name, e.g. /ground")->needs(keystore);
  app.add_option("--frames", o.frames, "Frames to receive before exit 0")->capture_default_str();
  app.add_option("--seconds", o.seconds, "Longest wait")->capture_default_str();
  app.add_option("--config", o.config, "Base Cyclone DDS XML configuration")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  try {
    return cyclone_check::run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclone-secure-check: %s\n", e.what());
    return 3;
  }
}
