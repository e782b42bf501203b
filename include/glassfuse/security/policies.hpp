#pragma once
// The DDS-Security documents of a glassfuse keystore: one governance for the fleet (what is
// encrypted, what is access controlled) and a permissions grant per role over glassfuse's topics.
// Topic names as the node uses them (components/node_parameters.hpp, ros/ros2_topics.hpp): under a
// node namespace too ("drone1/glassfuse/depth"), and the --ros2 wire's "rt/..." names.
#include <string>
#include <vector>

namespace glassfuse::security {

enum class Role { kOnboard, kSensors, kGround, kOperator };
const char* role_name(Role role);
Role parse_role(const std::string& name);  // SecurityError listing the roles for another name

// What a role may publish and subscribe, as DDS topic expressions (fnmatch patterns, as Fast DDS and
// Cyclone DDS match them). `node_namespace` empty: any namespace or none; else only that one's.
struct TopicGrant {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};
TopicGrant role_topics(Role role, const std::string& node_namespace = "");

// The topics of each protection class of the governance (patterns as above).
std::vector<std::string> protected_topics();  // parameters, compressed, map, octomap, diagnostics: encrypted
std::vector<std::string> onboard_topics();    // raw inputs and the raw fused output: kOnboardProtection
// The raw streams' protection kind: SIGN (AES-GMAC, authenticated, readable by an eavesdropper).
// Chosen from the measured cost (docs/security.md "Measured costs").
extern const char* const kOnboardProtection;

// The domains the documents cover: 0-230, the DDS-Security schema's range (Cyclone DDS refuses a
// document naming 232; glassfuse's --domain goes to 232, so 231 and 232 cannot be secured).
constexpr int kMaxSecuredDomain = 230;

std::string governance_xml();
// A grant for the certificate subject `subject` ("CN=/drone1/onboard"), valid over [not_before, not_after]
// (seconds since the epoch), default DENY.
std::string permissions_xml(const std::string& subject, Role role, const std::string& node_namespace,
                            int64_t not_before_unix, int64_t not_after_unix);

}  // namespace glassfuse::security
