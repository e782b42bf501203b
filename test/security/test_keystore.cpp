// The keystore library (security/keystore.hpp): SROS2's layout, files OpenSSL's own command line
// accepts, refusals that name the file, and ROS 2's variables with their meanings.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>

#include "glassfuse/security/keystore.hpp"
#include "glassfuse/security/security_config.hpp"

namespace glassfuse::security {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("glassfuse_keystore_" + name);
  fs::remove_all(dir);
  return dir;
}

EnclaveOptions role(Role r) {
  EnclaveOptions o;
  o.role = r;
  return o;
}

int openssl(const std::string& args) { return std::system(("openssl " + args + " >/dev/null 2>&1").c_str()); }

TEST(Keystore, SrosLayoutWithTwoCasAndFilesOpensslAccepts) {
  const fs::path ks = fresh_dir("layout");
  create_keystore(ks.string());
  create_enclave(ks.string(), "/drone1/onboard", role(Role::kOnboard));
  for (const char* f : {"public/identity_ca.cert.pem", "public/permissions_ca.cert.pem", "private/identity_ca.key.pem",
                        "private/permissions_ca.key.pem", "enclaves/governance.xml", "enclaves/governance.p7s"}) {
    EXPECT_TRUE(fs::is_regular_file(ks / f)) << f;
  }
  const fs::path enclave = ks / "enclaves/drone1/onboard";
  for (const char* f : {"cert.pem", "key.pem", "identity_ca.cert.pem", "permissions_ca.cert.pem", "governance.p7s",
                        "permissions.xml", "permissions.p7s"}) {
    EXPECT_TRUE(fs::is_regular_file(enclave / f)) << f;
  }
  struct stat st {};
  ASSERT_EQ(::stat((enclave / "key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  ASSERT_EQ(::stat((ks / "private/identity_ca.key.pem").c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);

  const auto files = enclave_files(ks.string(), "drone1/onboard/");
  EXPECT_EQ(files.certificate, (enclave / "cert.pem").string());
  EXPECT_EQ(check_enclave(files), "");
  const Certificate cert = Certificate::read_pem(files.certificate);
  EXPECT_EQ(cert.subject(), "CN=/drone1/onboard");
  EXPECT_NE(Certificate::read_pem(files.identity_ca).subject(), Certificate::read_pem(files.permissions_ca).subject());

  // OpenSSL's command line, independently of our code: the chain and both signatures verify,
  // and the permissions do not verify against the identity CA.
  EXPECT_EQ(openssl("verify -CAfile " + files.identity_ca + " " + files.certificate), 0);
  EXPECT_NE(openssl("verify -CAfile " + files.permissions_ca + " " + files.certificate), 0);
  EXPECT_EQ(openssl("smime -verify -text -in " + files.permissions + " -CAfile " + files.permissions_ca), 0);
  EXPECT_EQ(openssl("smime -verify -text -in " + files.governance + " -CAfile " + files.permissions_ca), 0);
  EXPECT_NE(openssl("smime -verify -text -in " + files.permissions + " -CAfile " + files.identity_ca), 0);

  const std::string grant = smime_verify(files.permissions, Certificate::read_pem(files.permissions_ca));
  EXPECT_NE(grant.find("<subject_name>CN=/drone1/onboard</subject_name>"), std::string::npos);
  EXPECT_NE(grant.find("<default>DENY</default>"), std::string::npos);

  const auto listed = list_enclaves(ks.string());
  ASSERT_EQ(listed.size(), 1u);
  EXPECT_EQ(listed[0].name, "/drone1/onboard");
  EXPECT_EQ(listed[0].role, "onboard");
  EXPECT_NEAR(static_cast<double>(listed[0].not_after_unix - std::time(nullptr)), 365.0 * 24 * 3600, 120.0);
}

TEST(Keystore, RefusesToReplaceAndRotatesOnRequest) {
  const fs::path ks = fresh_dir("replace");
  create_keystore(ks.string());
  EXPECT_THROW(create_keystore(ks.string()), SecurityError);  // not empty: never overwritten
  create_enclave(ks.string(), "/ground", role(Role::kGround));
  const auto files = enclave_files(ks.string(), "/ground");
  const std::string before = read_file(files.certificate);
  try {
    create_enclave(ks.string(), "/ground", role(Role::kGround));
    ADD_FAILURE() << "an existing enclave was replaced without --replace";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("--replace"), std::string::npos) << e.what();
  }
  EXPECT_EQ(read_file(files.certificate), before);
  EnclaveOptions rotate = role(Role::kOperator);
  rotate.replace = true;
  create_enclave(ks.string(), "/ground", rotate);
  EXPECT_NE(read_file(files.certificate), before);
  EXPECT_EQ(check_enclave(files), "");
  EXPECT_THROW(create_enclave(ks.string(), "/1drone", role(Role::kGround)), SecurityError);
  EXPECT_THROW(create_enclave(ks.string(), "/drone-1", role(Role::kGround)), SecurityError);
  EXPECT_THROW(create_enclave(ks.string(), "/", role(Role::kGround)), SecurityError);
}

TEST(Keystore, CheckNamesTheMissingOrBadFile) {
  const fs::path ks = fresh_dir("check");
  const fs::path other = fresh_dir("check_other");
  create_keystore(ks.string());
  create_keystore(other.string());
  create_enclave(ks.string(), "/a", role(Role::kGround));
  create_enclave(other.string(), "/a", role(Role::kGround));
  EnclaveOptions expired = role(Role::kGround);
  expired.validity = {-2 * 24 * 3600, -24 * 3600};
  create_enclave(ks.string(), "/old", expired);
  const auto a = enclave_files(ks.string(), "/a");
  const auto foreign = enclave_files(other.string(), "/a");

  EXPECT_EQ(check_enclave(foreign), "") << "consistent within its own keystore";
  auto mixed = a;
  mixed.certificate = foreign.certificate;
  mixed.private_key = foreign.private_key;
  std::string why = check_enclave(mixed);
  EXPECT_EQ(why.rfind(foreign.certificate, 0), 0u) << why;
  EXPECT_TRUE(why.find("local issuer") != std::string::npos || why.find("signature failure") != std::string::npos) << why;

  why = check_enclave(enclave_files(ks.string(), "/old"));
  EXPECT_EQ(why.rfind(enclave_files(ks.string(), "/old").certificate, 0), 0u) << why;
  EXPECT_NE(why.find("expired"), std::string::npos) << why;

  auto wrong_key = a;
  wrong_key.private_key = foreign.private_key;
  why = check_enclave(wrong_key);
  EXPECT_EQ(why.rfind(foreign.private_key, 0), 0u) << why;

  auto foreign_grant = a;
  foreign_grant.permissions = foreign.permissions;
  why = check_enclave(foreign_grant);
  EXPECT_EQ(why.rfind(foreign.permissions, 0), 0u) << why;

  // A grant edited after signing: its signature no longer verifies.
  const fs::path tampered = fs::path(::testing::TempDir()) / "glassfuse_tampered_permissions.p7s";
  std::string text = read_file(a.permissions);
  const auto at = text.find("<default>DENY</default>");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 23, "<default>ALLOW</default>");
  std::ofstream(tampered) << text;
  auto tampered_files = a;
  tampered_files.permissions = tampered.string();
  why = check_enclave(tampered_files);
  EXPECT_EQ(why.rfind(tampered.string(), 0), 0u) << why;

  fs::remove(a.governance);
  EXPECT_EQ(check_enclave(a), a.governance + ": missing");
}

TEST(Roles, PoliciesOverTheProjectsTopicNames) {
  auto has = [](const std::vector<std::string>& v, const std::string& t) {
    return std::find(v.begin(), v.end(), t) != v.end();
  };
  const TopicGrant sensors = role_topics(Role::kSensors);
  EXPECT_TRUE(has(sensors.publish, "glassfuse/depth"));
  EXPECT_TRUE(has(sensors.publish, "*/glassfuse/range"));
  EXPECT_TRUE(has(sensors.publish, "rt/tof/depth/image_raw"));
  EXPECT_FALSE(has(sensors.publish, "glassfuse/fused_depth"));
  EXPECT_TRUE(sensors.subscribe.empty());
  const TopicGrant ground = role_topics(Role::kGround);
  EXPECT_TRUE(ground.publish.empty());
  for (const char* t : {"glassfuse/fused_depth", "glassfuse/fused_depth/compressed", "glassfuse/map",
                        "glassfuse/diagnostics", "rt/glassfuse/fused_depth"}) {
    EXPECT_TRUE(has(ground.subscribe, t)) << t;
  }
  EXPECT_FALSE(has(ground.subscribe, "glassfuse/parameter_reply"));
  EXPECT_FALSE(has(ground.subscribe, "glassfuse/depth"));
  const TopicGrant op = role_topics(Role::kOperator);
  EXPECT_TRUE(has(op.publish, "glassfuse/parameter_request"));
  EXPECT_TRUE(has(op.subscribe, "glassfuse/parameter_reply"));
  const TopicGrant onboard = role_topics(Role::kOnboard, "/drone1/");
  EXPECT_TRUE(has(onboard.subscribe, "drone1/glassfuse/depth"));
  EXPECT_TRUE(has(onboard.publish, "drone1/glassfuse/fused_depth/compressed"));
  EXPECT_TRUE(has(onboard.publish, "rt/drone1/glassfuse/detections"));
  // mapper --ros2's octomap_msgs/Octomap: written onboard, read on the ground, encrypted as glassfuse/octomap.
  EXPECT_TRUE(has(onboard.publish, "rt/drone1/glassfuse/octomap"));
  EXPECT_TRUE(has(ground.subscribe, "rt/glassfuse/octomap"));
  EXPECT_TRUE(has(protected_topics(), "rt/glassfuse/octomap"));
  EXPECT_FALSE(has(onboard.subscribe, "glassfuse/depth")) << "another drone's topics";
  EXPECT_THROW(parse_role("admin"), SecurityError);
}

// ROS 2's variables with their meanings (security_config.hpp).
using Vars = std::map<std::string, std::string>;
class Env {
 public:
  explicit Env(std::map<std::string, std::string> vars) : vars_(std::move(vars)) {}
  Environment lookup() const {
    return [this](const char* name) -> const char* {
      const auto it = vars_.find(name);
      return it == vars_.end() ? nullptr : it->second.c_str();
    };
  }

 private:
  std::map<std::string, std::string> vars_;
};

TEST(SecurityConfig, RosVariablesWithTheirMeanings) {
  const fs::path ks = fresh_dir("env");
  create_keystore(ks.string());
  create_enclave(ks.string(), "/node", role(Role::kOnboard));
  create_enclave(ks.string(), "/other", role(Role::kGround));

  EXPECT_FALSE(resolve_security({}, Env(Vars{}).lookup()).files.enabled());
  EXPECT_FALSE(resolve_security({}, Env(Vars{{"ROS_SECURITY_KEYSTORE", ks.string()}}).lookup()).files.enabled())
      << "ROS 2: the keystore alone does not enable security";
  EXPECT_FALSE(resolve_security({}, Env(Vars{{"ROS_SECURITY_ENABLE", "True"}}).lookup()).files.enabled())
      << "ROS 2: exactly \"true\"";

  auto on = resolve_security({}, Env(Vars{{"ROS_SECURITY_ENABLE", "true"},
                                      {"ROS_SECURITY_KEYSTORE", ks.string()},
                                      {"ROS_SECURITY_ENCLAVE_OVERRIDE", "/node"}})
                                     .lookup());
  EXPECT_EQ(on.files.certificate, (ks / "enclaves/node/cert.pem").string());
  // The override wins over --enclave, as over a node's enclave in ROS 2.
  on = resolve_security({"", "/other"}, Env(Vars{{"ROS_SECURITY_ENABLE", "true"},
                                             {"ROS_SECURITY_KEYSTORE", ks.string()},
                                             {"ROS_SECURITY_ENCLAVE_OVERRIDE", "/node"}})
                                            .lookup());
  EXPECT_EQ(on.files.certificate, (ks / "enclaves/node/cert.pem").string());
  EXPECT_NE(on.notice.find("overrides --enclave /other"), std::string::npos) << on.notice;
  // --keystore wins over the variable.
  on = resolve_security({ks.string(), "/other"}, Env(Vars{{"ROS_SECURITY_KEYSTORE", "/nowhere"}}).lookup());
  EXPECT_EQ(on.files.certificate, (ks / "enclaves/other/cert.pem").string());

  // Enforce: no start, the missing file named.
  const std::string missing = (ks / "enclaves/absent/identity_ca.cert.pem").string();
  try {
    resolve_security({}, Env(Vars{{"ROS_SECURITY_ENABLE", "true"},
                              {"ROS_SECURITY_STRATEGY", "Enforce"},
                              {"ROS_SECURITY_KEYSTORE", ks.string()},
                              {"ROS_SECURITY_ENCLAVE_OVERRIDE", "/absent"}})
                             .lookup());
    ADD_FAILURE() << "Enforce started without files";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find(missing + ": missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(resolve_security({}, Env(Vars{{"ROS_SECURITY_ENABLE", "true"}, {"ROS_SECURITY_STRATEGY", "Enforce"}}).lookup()),
               SecurityError);
  // A flag asks for security explicitly: enforced unless Permissive is set.
  EXPECT_THROW(resolve_security({ks.string(), "/absent"}, Env(Vars{}).lookup()), SecurityError);
  // Permissive (ROS 2's default): runs without security and says so, naming the file.
  const auto permissive = resolve_security({ks.string(), "/absent"}, Env(Vars{{"ROS_SECURITY_STRATEGY", "Permissive"}}).lookup());
  EXPECT_FALSE(permissive.files.enabled());
  EXPECT_NE(permissive.notice.find("WITHOUT security"), std::string::npos) << permissive.notice;
  EXPECT_NE(permissive.notice.find(missing), std::string::npos) << permissive.notice;
  const auto unset = resolve_security({}, Env(Vars{{"ROS_SECURITY_ENABLE", "true"}}).lookup());
  EXPECT_FALSE(unset.files.enabled());
  EXPECT_NE(unset.notice.find("no keystore"), std::string::npos) << unset.notice;
}

}  // namespace
}  // namespace glassfuse::security
