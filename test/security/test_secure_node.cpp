// A secured node process (`glassfuse node --keystore K --enclave /onboard`) and peers in this process
// with every role, without security, from another CA and expired (issue 26, docs/security.md). Each
// test has its own domain on localhost; a Fast DDS security handshake takes a second or more, so the
// waits for what must happen are generous (20 s) and those for what must not are 8 s.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <thread>
#include <tuple>

#include "CompressedFusedDepthPubSubTypes.h"
#include "component/component_fixture.hpp"
#include "glassfuse/dds_tools/fused_subscription.hpp"
#include "glassfuse/security/keystore.hpp"
#include "support/child_process.hpp"
#include "support/test_keystore.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;
using security::Role;

constexpr auto kMust = 20s;    // for a match that must happen (handshakes included)
constexpr auto kMustNot = 8s;  // for one that must not (a secured match here takes 1-3 s)

class SecureNodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    Enclaves all = node_sensors_ground();
    all.emplace_back("/operator", Role::kOperator);
    keystore_ = make_test_keystore(::testing::TempDir(), "glassfuse_secure_node_keystore", all);
    // The same name and role in another keystore: another CA.
    foreign_ = make_test_keystore(::testing::TempDir(), "glassfuse_secure_node_foreign", {{"/operator", Role::kOperator}});
    security::EnclaveOptions o;
    o.role = Role::kOperator;
    o.validity = {-2 * 24 * 3600, -24 * 3600};
    security::create_enclave(keystore_, "/expired", o);
  }

  static void TearDownTestSuite() {
    fs::remove_all(keystore_);
    fs::remove_all(foreign_);
  }

  void start_node(int domain, std::vector<std::string> extra = {}) {
    domain_ = domain;
    std::vector<std::string> args{GLASSFUSE_CLI, "node",     "--localhost", "--domain", std::to_string(domain),
                                  "--duration",  "120",      "--quiet",     "--keystore", keystore_,
                                  "--enclave",   "/onboard"};
    args.insert(args.end(), extra.begin(), extra.end());
    node_ = std::make_unique<ChildProcess>(args, ::testing::TempDir() + "glassfuse_secure_node_" +
                                                      std::to_string(domain) + ".log");
    ASSERT_TRUE(node_->started());
  }

  dds::TransportOptions peer(const std::string& enclave, const std::string& keystore = "") const {
    dds::TransportOptions t = loopback_options(domain_);
    if (!enclave.empty()) t.security = security::enclave_files(keystore.empty() ? keystore_ : keystore, enclave);
    return t;
  }

  // Frames from a sensors participant until `until` says stop (or 10 s pass).
  void feed(dds::Participant& sensors, const std::function<bool()>& until) {
    const ComponentParameters topics;
    dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth(sensors, topics.depth_topic, "depth_writer");
    dds::Writer<msg::Range, msg::RangePubSubType> range(sensors, topics.range_topic, "range_writer");
    ASSERT_TRUE(depth.wait_for_readers(1, kMust)) << node_->output();
    ASSERT_TRUE(range.wait_for_readers(1, kMust));
    std::this_thread::sleep_for(300ms);  // the node's side of both matches
    const cv::Mat frame = pane_frame_mm();
    for (int i = 0; i < 100 && !until(); ++i) {
      const int64_t stamp = (i + 1) * kFramePeriodNs;
      ASSERT_TRUE(range.write(range_message(2.0f, stamp)));
      ASSERT_TRUE(depth.write(depth_message(frame, stamp, i)));
      std::this_thread::sleep_for(100ms);
    }
  }

  void TearDown() override {
    if (node_) {
      EXPECT_EQ(node_->stop(10s), 0) << node_->output();
    }
  }

  static std::string keystore_, foreign_;
  int domain_ = 0;
  std::unique_ptr<ChildProcess> node_;
};
std::string SecureNodeTest::keystore_, SecureNodeTest::foreign_;

TEST_F(SecureNodeTest, GroundReadsFusedAndCompressedButItsParameterSetIsRefused) {
  start_node(213);
  dds::Participant sensors(peer("/sensors"));
  dds::Participant ground(peer("/ground"));
  const ComponentParameters topics;
  Inbox<msg::FusedDepth> fused, compressed;
  dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType> fused_reader(
      ground, topics.fused_topic, "fused_reader_reliable", [&](msg::FusedDepth&& m) { fused.push(std::move(m)); });
  dds_tools::FusedSubscription remote(ground, {topics.compressed_topic, true, true},
                                      [&](msg::FusedDepth&& f, size_t, const std::string&) { compressed.push(std::move(f)); });
  ASSERT_TRUE(fused_reader.wait_for_writers(1, kMust)) << node_->output();
  ASSERT_TRUE(remote.wait_for_publisher(kMust)) << node_->output();
  feed(sensors, [&] { return fused.wait_for(5, 0ms) >= 5 && compressed.wait_for(5, 0ms) >= 5; });
  ASSERT_GE(fused.wait_for(5, 5s), 5u) << node_->output();
  ASSERT_GE(compressed.wait_for(5, 5s), 5u) << node_->output();
  const auto last = fused.messages().back();
  ASSERT_EQ(last.detections().size(), 1u);
  EXPECT_NEAR(last.detections()[0].depth(), 2.0f, 0.005f);
  EXPECT_EQ(compressed.messages().back().width(), 640u);

  // Its grant has no parameter_request: access control refuses the request writer itself, and a
  // ground station's reply reader (had it one) would never match the node's.
  try {
    ParameterClient client(ground, "/glassfuse");
    EXPECT_FALSE(client.wait_for_service(kMustNot)) << "a ground enclave reached the parameter service";
    EXPECT_THROW(client.set({{"sonar.enabled", false}}, 3s), dds::DdsError);
  } catch (const dds::DdsError& e) {
    EXPECT_NE(std::string(e.what()).find("glassfuse/parameter_re"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("DDS-Security"), std::string::npos) << e.what();
  }
}

TEST_F(SecureNodeTest, OperatorSetsAParameter) {
  start_node(214);
  dds::Participant op(peer("/operator"));
  ParameterClient client(op, "/glassfuse");
  ASSERT_TRUE(client.wait_for_service(kMust)) << node_->output();
  std::this_thread::sleep_for(300ms);
  const auto reply = client.set({{"sonar.enabled", false}}, 5s);
  EXPECT_TRUE(reply.successful()) << reply.reason();
  const auto got = client.get({"sonar.enabled"}, 5s);
  ASSERT_EQ(got.parameters().size(), 1u);
  EXPECT_FALSE(got.parameters()[0].value().bool_value());
}

TEST_F(SecureNodeTest, UnauthenticatedParticipantDiscoversNothingReadsNothingSetsNothing) {
  start_node(215);
  dds::Participant outsider(peer(""));
  dds::Participant ground(peer("/ground"));  // the control: a member matches in the same time
  const ComponentParameters topics;
  Inbox<msg::FusedDepth> fused;
  dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType> control(ground, topics.fused_topic, "fused_reader_reliable",
                                                                   [](msg::FusedDepth&&) {});
  dds::Reader<msg::FusedDepth, msg::FusedDepthPubSubType> reader(
      outsider, topics.fused_topic, "fused_reader_reliable", [&](msg::FusedDepth&& m) { fused.push(std::move(m)); });
  dds::Reader<msg::Diagnostics, msg::DiagnosticsPubSubType> diagnostics(outsider, topics.diagnostics_topic,
                                                                        "service_reader", [](msg::Diagnostics&&) {});
  ParameterClient client(outsider, "/glassfuse");
  ASSERT_TRUE(control.wait_for_writers(1, kMust)) << node_->output();
  EXPECT_FALSE(reader.wait_for_writers(1, kMustNot));
  EXPECT_EQ(diagnostics.matched(), 0);
  EXPECT_FALSE(client.wait_for_service(1s));
  EXPECT_THROW(client.set({{"sonar.enabled", false}}, 2s), dds::DdsError);
  EXPECT_EQ(fused.wait_for(1, 0ms), 0u);
  // Nor does it feed the node: a clear DepthFrame writer matches no reader.
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth(outsider, topics.depth_topic, "depth_writer");
  EXPECT_FALSE(depth.wait_for_readers(1, 2s));
}

TEST_F(SecureNodeTest, SensorsEnclaveCannotPublishFusedDepth) {
  start_node(216);
  dds::Participant sensors(peer("/sensors"));
  const ComponentParameters topics;
  // Its own access control refuses the writer; the node's readers would refuse its match too.
  EXPECT_THROW((dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType>(sensors, topics.fused_topic, "fused_writer")),
               dds::DdsError);
  EXPECT_THROW((dds::Writer<msg::ParameterRequest, msg::ParameterRequestPubSubType>(
                   sensors, topics.parameter_request_topic, "parameter_request_writer")),
               dds::DdsError);
  // What it is for, it may do (the control).
  dds::Writer<msg::DepthFrame, msg::DepthFramePubSubType> depth(sensors, topics.depth_topic, "depth_writer");
  EXPECT_TRUE(depth.wait_for_readers(1, kMust)) << node_->output();
}

TEST_F(SecureNodeTest, CertificateOfAnotherCaAndAnExpiredOneAreRefused) {
  start_node(217);
  // Another fleet's operator: a valid enclave of its own keystore, unknown to ours. It starts, and
  // authentication with the node fails.
  {
    dds::Participant stranger(peer("/operator", foreign_));
    ParameterClient client(stranger, "/glassfuse");
    EXPECT_FALSE(client.wait_for_service(kMustNot)) << "an enclave of another CA reached the parameter service";
  }
  // Another CA's certificate presented with our CA's files: Fast DDS refuses the participant itself.
  {
    auto mixed = peer("/operator");
    const auto foreign = security::enclave_files(foreign_, "/operator");
    mixed.security.certificate = foreign.certificate;
    mixed.security.private_key = foreign.private_key;
    EXPECT_THROW(dds::Participant{mixed}, dds::DdsError);
  }
  // An expired certificate (the files bypass our own check: this is what Fast DDS does with them).
  EXPECT_THROW(dds::Participant{peer("/expired")}, dds::DdsError);
  // And the control: our own operator in the same node's time.
  dds::Participant op(peer("/operator"));
  ParameterClient client(op, "/glassfuse");
  EXPECT_TRUE(client.wait_for_service(kMust)) << node_->output();
}

// `glassfuse security`: what it makes, lists, checks and refuses, with its exit codes.
TEST(SecureNodeStart, SecurityCommandMakesListsChecksAndRefuses) {
  const std::string keystore =
      (fs::path(::testing::TempDir()) / ("glassfuse_security_cli_" + std::to_string(::getpid()))).string();
  fs::remove_all(keystore);
  const std::string log = ::testing::TempDir() + "glassfuse_security_cli.log";
  auto run = [&](std::vector<std::string> args) {
    args.insert(args.begin(), {GLASSFUSE_CLI, "security"});
    ChildProcess cli(args, log);
    const int status = cli.wait_exit(20s);
    return std::pair{status, cli.output()};
  };
  EXPECT_EQ(run({"create-keystore", keystore}).first, 0);
  EXPECT_EQ(run({"create-enclave", keystore, "/drone1/ground", "--role", "ground", "--days", "30"}).first, 0);
  auto [status, out] = run({"list-enclaves", keystore});
  EXPECT_EQ(status, 0);
  EXPECT_NE(out.find("/drone1/ground  role ground  CN=/drone1/ground  until "), std::string::npos) << out;
  std::tie(status, out) = run({"check", keystore, "/drone1/ground"});
  EXPECT_EQ(status, 0) << out;
  EXPECT_NE(out.find("enclave /drone1/ground: ok"), std::string::npos) << out;
  std::tie(status, out) = run({"create-keystore", keystore});
  EXPECT_EQ(status, 1);
  EXPECT_NE(out.find("never overwritten"), std::string::npos) << out;
  std::tie(status, out) = run({"create-enclave", keystore, "/drone1/ground", "--role", "operator"});
  EXPECT_EQ(status, 1);
  EXPECT_NE(out.find("--replace"), std::string::npos) << out;
  std::tie(status, out) = run({"check", keystore, "/nobody"});
  EXPECT_EQ(status, 1);
  EXPECT_NE(out.find(keystore + "/enclaves/nobody/identity_ca.cert.pem: missing"), std::string::npos) << out;
  EXPECT_EQ(run({"create-enclave", keystore, "/x", "--role", "admin"}).first, 2) << "a usage error";
  fs::remove_all(keystore);
}

// create-enclave --namespace: a drone's enclave is granted its own namespace's topics only.
TEST(SecureNodeStart, NamespaceGrantCoversOneDronesTopicsOnly) {
  const std::string keystore = make_test_keystore(::testing::TempDir(), "glassfuse_secure_ns_keystore", {});
  security::EnclaveOptions o;
  o.role = Role::kOnboard;
  o.node_namespace = "drone1";
  security::create_enclave(keystore, "/drone1/onboard", o);
  dds::TransportOptions t = loopback_options(218);
  t.security = security::enclave_files(keystore, "/drone1/onboard");
  dds::Participant drone1(t);
  EXPECT_NO_THROW((dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType>(drone1, "drone1/glassfuse/fused_depth",
                                                                          "fused_writer")));
  EXPECT_THROW((dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType>(drone1, "drone2/glassfuse/fused_depth",
                                                                       "fused_writer")),
               dds::DdsError);
  EXPECT_THROW((dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType>(drone1, "glassfuse/fused_depth", "fused_writer")),
               dds::DdsError);
  fs::remove_all(keystore);
}

TEST(SecureNodeStart, EnforceWithoutFilesRefusesToStartNamingTheFile) {
  const std::string keystore =
      (fs::path(::testing::TempDir()) / ("glassfuse_secure_start_keystore_" + std::to_string(::getpid()))).string();
  fs::remove_all(keystore);
  security::create_keystore(keystore);
  security::EnclaveOptions o;
  o.role = Role::kOnboard;
  security::create_enclave(keystore, "/onboard", o);
  const auto files = security::enclave_files(keystore, "/onboard");
  fs::remove(files.permissions);
  const std::string log = ::testing::TempDir() + "glassfuse_secure_start.log";
  {
    ChildProcess node({GLASSFUSE_CLI, "node", "--localhost", "--domain", "218", "--duration", "5", "--keystore", keystore,
                       "--enclave", "/onboard"},
                      log);
    EXPECT_EQ(node.wait_exit(20s), 1) << node.output();
    EXPECT_NE(node.output().find(files.permissions + ": missing"), std::string::npos) << node.output();
  }
  // ROS 2's variables: Enforce refuses the same way; Permissive starts, without security, and says so.
  auto with_strategy = [&](const std::string& strategy, const char* seconds) {
    return std::make_unique<ChildProcess>(
        std::vector<std::string>{"/usr/bin/env", "ROS_SECURITY_ENABLE=true", "ROS_SECURITY_STRATEGY=" + strategy,
                                 "ROS_SECURITY_KEYSTORE=" + keystore, "ROS_SECURITY_ENCLAVE_OVERRIDE=/onboard",
                                 GLASSFUSE_CLI, "node", "--localhost", "--domain", "218", "--duration", seconds},
        log);
  };
  auto enforced = with_strategy("Enforce", "5");
  EXPECT_EQ(enforced->wait_exit(20s), 1) << enforced->output();
  EXPECT_NE(enforced->output().find(files.permissions + ": missing"), std::string::npos) << enforced->output();
  enforced.reset();
  auto permissive = with_strategy("Permissive", "1");
  EXPECT_EQ(permissive->wait_exit(20s), 0) << permissive->output();
  EXPECT_NE(permissive->output().find("running WITHOUT security"), std::string::npos) << permissive->output();
  EXPECT_NE(permissive->output().find(files.permissions), std::string::npos) << permissive->output();
  fs::remove_all(keystore);
}

}  // namespace
}  // namespace glassfuse::test
