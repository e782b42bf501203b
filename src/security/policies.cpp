#include "glassfuse/security/policies.hpp"

#include <cstdint>
#include <ctime>

#include "glassfuse/security/pki.hpp"

namespace glassfuse::security {

namespace {

// glassfuse's own topics (relative names: the node puts them under --namespace).
const std::vector<std::string> kInputs = {"glassfuse/depth", "glassfuse/range", "glassfuse/pose"};
const std::vector<std::string> kRawOutputs = {"glassfuse/fused_depth"};
const std::vector<std::string> kRemoteOutputs = {"glassfuse/fused_depth/compressed", "glassfuse/map",
                                                 "glassfuse/diagnostics", "glassfuse/octomap"};
const std::vector<std::string> kRequests = {"glassfuse/parameter_request"};
const std::vector<std::string> kReplies = {"glassfuse/parameter_reply", "glassfuse/parameter_events"};
// The --ros2 wire's default names (docs/ros2.md), which ROS 2 puts under "rt/" and the namespace.
const std::vector<std::string> kRos2Inputs = {"tof/depth/image_raw", "tof/depth/camera_info", "sonar/range", "tof/pose"};
const std::vector<std::string> kRos2Outputs = {"glassfuse/fused_depth", "glassfuse/glass_mask", "glassfuse/detections"};
// `mapper --ros2`'s octree (octomap_msgs/Octomap): over the radio like glassfuse/octomap, so encrypted as it is.
const std::vector<std::string> kRos2RemoteOutputs = {"glassfuse/octomap"};

// A glassfuse topic as it appears on the wire, in or out of a namespace.
void add_glassfuse(std::vector<std::string>& out, const std::vector<std::string>& names, const std::string& ns) {
  for (const auto& n : names) {
    if (ns.empty()) {
      out.push_back(n);
      out.push_back("*/" + n);
    } else {
      out.push_back(ns + "/" + n);
    }
  }
}

void add_ros2(std::vector<std::string>& out, const std::vector<std::string>& names, const std::string& ns) {
  for (const auto& n : names) {
    if (ns.empty()) {
      out.push_back("rt/" + n);
      out.push_back("rt/*/" + n);
    } else {
      out.push_back("rt/" + ns + "/" + n);
    }
  }
}

std::string strip_slashes(std::string text) {
  while (!text.empty() && text.front() == '/') text.erase(text.begin());
  while (!text.empty() && text.back() == '/') text.pop_back();
  return text;
}

std::string topics_element(const std::vector<std::string>& topics, const std::string& indent) {
  std::string xml = indent + "<topics>\n";
  for (const auto& t : topics) xml += indent + "  <topic>" + t + "</topic>\n";
  return xml + indent + "</topics>\n";
}

std::string iso_time(int64_t unix_s) { return utc_time(unix_s, "%Y-%m-%dT%H:%M:%S"); }

// `kind`: ENCRYPT (AES-GCM: secret and authenticated), SIGN (AES-GMAC: authenticated only) or NONE.
std::string topic_rule(const std::string& expression, const std::string& kind) {
  const bool encrypted = kind == "ENCRYPT";
  return std::string("        <topic_rule>\n") + "          <topic_expression>" + expression + "</topic_expression>\n" +
         "          <enable_discovery_protection>" + (encrypted ? "true" : "false") + "</enable_discovery_protection>\n" +
         "          <enable_liveliness_protection>false</enable_liveliness_protection>\n" +
         "          <enable_read_access_control>true</enable_read_access_control>\n" +
         "          <enable_write_access_control>true</enable_write_access_control>\n" +
         "          <metadata_protection_kind>" + kind + "</metadata_protection_kind>\n" +
         "          <data_protection_kind>" + kind + "</data_protection_kind>\n" + "        </topic_rule>\n";
}

}  // namespace

const char* const kOnboardProtection = "SIGN";

const char* role_name(Role role) {
  switch (role) {
    case Role::kOnboard: return "onboard";
    case Role::kSensors: return "sensors";
    case Role::kGround: return "ground";
    case Role::kOperator: return "operator";
  }
  return "?";
}

Role parse_role(const std::string& name) {
  for (Role r : {Role::kOnboard, Role::kSensors, Role::kGround, Role::kOperator}) {
    if (name == role_name(r)) return r;
  }
  throw SecurityError("no role '" + name + "' (onboard, sensors, ground, operator)");
}

TopicGrant role_topics(Role role, const std::string& node_namespace) {
  const std::string ns = strip_slashes(node_namespace);
  TopicGrant g;
  switch (role) {
    case Role::kSensors:
      add_glassfuse(g.publish, kInputs, ns);
      add_ros2(g.publish, kRos2Inputs, ns);
      break;
    case Role::kOnboard:  // the node and the mapper (which reads the fused stream)
      add_glassfuse(g.subscribe, kInputs, ns);
      add_glassfuse(g.subscribe, kRawOutputs, ns);
      add_glassfuse(g.subscribe, kRequests, ns);
      add_ros2(g.subscribe, kRos2Inputs, ns);
      add_glassfuse(g.publish, kRawOutputs, ns);
      add_glassfuse(g.publish, kRemoteOutputs, ns);
      add_glassfuse(g.publish, kReplies, ns);
      add_ros2(g.publish, kRos2Outputs, ns);
      add_ros2(g.publish, kRos2RemoteOutputs, ns);
      break;
    case Role::kOperator:
      add_glassfuse(g.publish, kRequests, ns);
      add_glassfuse(g.subscribe, kReplies, ns);
      [[fallthrough]];
    case Role::kGround:
      add_glassfuse(g.subscribe, kRawOutputs, ns);
      add_glassfuse(g.subscribe, kRemoteOutputs, ns);
      add_ros2(g.subscribe, kRos2Outputs, ns);
      add_ros2(g.subscribe, kRos2RemoteOutputs, ns);
      break;
  }
  return g;
}

std::vector<std::string> protected_topics() {
  std::vector<std::string> t;
  add_glassfuse(t, kRequests, "");
  add_glassfuse(t, kReplies, "");
  add_glassfuse(t, kRemoteOutputs, "");
  add_ros2(t, kRos2RemoteOutputs, "");
  return t;
}

std::vector<std::string> onboard_topics() {
  std::vector<std::string> t;
  add_glassfuse(t, kInputs, "");
  add_glassfuse(t, kRawOutputs, "");
  add_ros2(t, kRos2Inputs, "");
  add_ros2(t, kRos2Outputs, "");
  return t;
}

static std::string domains_element() {
  return "<domains><id_range><min>0</min><max>" + std::to_string(kMaxSecuredDomain) + "</max></id_range></domains>";
}

std::string governance_xml() {
  std::string rules;
  for (const auto& t : protected_topics()) rules += topic_rule(t, "ENCRYPT");
  for (const auto& t : onboard_topics()) rules += topic_rule(t, kOnboardProtection);
  rules += topic_rule("*", "ENCRYPT");  // anything else: encrypted and, by the grants' default DENY, refused
  return std::string("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n") +
         "<!-- glassfuse governance (glassfuse security create-keystore): docs/security.md -->\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
         "  <domain_access_rules>\n"
         "    <domain_rule>\n"
         "      " + domains_element() + "\n"
         "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
         "      <enable_join_access_control>true</enable_join_access_control>\n"
         "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
         "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
         "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
         "      <topic_access_rules>\n" +
         rules +
         "      </topic_access_rules>\n"
         "    </domain_rule>\n"
         "  </domain_access_rules>\n"
         "</dds>\n";
}

std::string permissions_xml(const std::string& subject, Role role, const std::string& node_namespace,
                            int64_t not_before_unix, int64_t not_after_unix) {
  const TopicGrant g = role_topics(role, node_namespace);
  std::string rule = "      <allow_rule>\n        " + domains_element() + "\n";
  if (!g.publish.empty()) rule += "        <publish>\n" + topics_element(g.publish, "          ") + "        </publish>\n";
  if (!g.subscribe.empty()) {
    rule += "        <subscribe>\n" + topics_element(g.subscribe, "          ") + "        </subscribe>\n";
  }
  rule += "      </allow_rule>\n";
  return std::string("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n") + "<!-- glassfuse role: " + role_name(role) +
         (node_namespace.empty() ? std::string() : "; namespace: " + strip_slashes(node_namespace)) + " -->\n" +
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
         "  <permissions>\n"
         "    <grant name=\"" + subject + "\">\n"
         "      <subject_name>" + subject + "</subject_name>\n"
         "      <validity>\n"
         "        <not_before>" + iso_time(not_before_unix) + "</not_before>\n"
         "        <not_after>" + iso_time(not_after_unix) + "</not_after>\n"
         "      </validity>\n" + rule +
         "      <default>DENY</default>\n"
         "    </grant>\n"
         "  </permissions>\n"
         "</dds>\n";
}

}  // namespace glassfuse::security
