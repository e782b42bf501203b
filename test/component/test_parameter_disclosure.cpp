// The parameter service tells a remote caller nothing it should not know (issue 26, docs/security.md):
// map.prior_file is read-only and refused unread (the reply is the same for a secret file, a missing
// one and a readable map), refusals repeat at most 200 characters of what was sent, and a request
// above the size bound is refused whole.
#include <fstream>
#include <string>

#include "component/component_fixture.hpp"
#include "glassfuse/components/parameter_service.hpp"

namespace glassfuse::test {
namespace {

constexpr int kDomain = 210;

TEST_F(ComponentTest, PriorFileIsReadOnlyAndTheReplyNeverSaysWhetherAPathExists) {
  start(kDomain);
  const std::string readable = ::testing::TempDir() + "/glassfuse_disclosure_secret.yaml";
  {
    std::ofstream out(readable);
    out << "format: glassfuse-map\nversion: 1\nframe_id: 'SECRET_TOKEN_abc123'\npanes: []\n";
  }
  const std::string missing = ::testing::TempDir() + "/glassfuse_disclosure_missing.yaml";
  std::string first_reason;
  for (const std::string& path : {std::string("/etc/shadow"), missing, readable}) {
    const auto reply = client->set({{"map.prior_file", path}}, 3s);
    EXPECT_FALSE(reply.successful()) << path;
    EXPECT_NE(reply.reason().find("map.prior_file"), std::string::npos) << reply.reason();
    EXPECT_NE(reply.reason().find("read-only"), std::string::npos) << reply.reason();
    EXPECT_EQ(reply.reason().find(path), std::string::npos) << reply.reason();
    EXPECT_EQ(reply.reason().find("SECRET"), std::string::npos) << reply.reason();
    EXPECT_EQ(reply.reason().find("no such file"), std::string::npos) << reply.reason();
    if (first_reason.empty()) first_reason = reply.reason();
    EXPECT_EQ(reply.reason(), first_reason) << "a reply that differs by path tells the caller about the path";
  }
  EXPECT_EQ(std::get<std::string>(get_node_parameter(node->parameters(), "map.prior_file")), "");
  const auto described = client->describe({"map.prior_file"}, 3s);
  ASSERT_EQ(described.descriptors().size(), 1u);
  EXPECT_TRUE(described.descriptors()[0].read_only());
  // A preset change does not reset the start-up option either.
  ASSERT_TRUE(client->set({{"preset", std::string("preset2")}}, 3s).successful());
  ASSERT_EQ(events.wait_for(1, 3s), 1u);
  const auto announced = events.messages();  // a copy: keep it while reading it
  ASSERT_FALSE(announced[0].changed().empty());
  for (const auto& p : announced[0].changed()) EXPECT_NE(p.name(), "map.prior_file");
}

TEST_F(ComponentTest, RefusalsEchoAtMost200CharactersOfAValueOrName) {
  start(kDomain + 1);
  const std::string long_value(10'000, 'x');
  auto reply = client->set({{"speckle.r_bright", long_value}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("speckle.r_bright"), std::string::npos) << reply.reason().substr(0, 300);
  EXPECT_EQ(reply.reason().find(std::string(201, 'x')), std::string::npos) << "more than 200 characters echoed";
  EXPECT_NE(reply.reason().find(std::string(200, 'x') + "... (10000 characters)"), std::string::npos)
      << reply.reason().substr(0, 300);
  EXPECT_LT(reply.reason().size(), 400u);

  const std::string long_name = "no.such." + std::string(5'000, 'n');
  reply = client->set({{long_name, 1.0}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_LT(reply.reason().size(), 400u);
  EXPECT_NE(reply.reason().find("no such parameter"), std::string::npos) << reply.reason();
  reply = client->get({long_name}, 3s);
  EXPECT_FALSE(reply.successful());
  ASSERT_EQ(reply.parameters().size(), 1u);
  EXPECT_LE(reply.parameters()[0].name().size(), 230u);
  EXPECT_LT(reply.reason().size(), 400u);

  // Control characters are not passed on to the operator's terminal.
  reply = client->set({{"speckle.r_bright", std::string("\x1b[2Jbig")}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_EQ(reply.reason().find('\x1b'), std::string::npos);
  EXPECT_NE(reply.reason().find("?[2Jbig"), std::string::npos) << reply.reason();
}

TEST_F(ComponentTest, RequestAboveTheSizeBoundIsRefusedWholeAndUnread) {
  start(kDomain + 2);
  const std::string huge(100 * 1024, 'y');  // the 100 KB value the issue saw echoed whole
  auto reply = client->set({{"circularity.threshold", 0.7}, {"speckle.r_bright", huge}}, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("request refused"), std::string::npos) << reply.reason().substr(0, 300);
  EXPECT_NE(reply.reason().find(std::to_string(ParameterService::kMaxRequestBytes)), std::string::npos);
  EXPECT_EQ(reply.reason().find("yyyy"), std::string::npos);
  EXPECT_EQ(reply.reason().find("circularity"), std::string::npos) << "nothing in it is looked at";
  EXPECT_DOUBLE_EQ(node->parameters().pipeline.circularity.threshold, 0.5);

  std::vector<ParameterAssignment> many(ParameterService::kMaxRequestItems + 1, {"circularity.threshold", 0.7});
  reply = client->set(many, 3s);
  EXPECT_FALSE(reply.successful());
  EXPECT_NE(reply.reason().find("request refused"), std::string::npos) << reply.reason();
  EXPECT_DOUBLE_EQ(node->parameters().pipeline.circularity.threshold, 0.5);

  // The legitimate extreme: every parameter the node has, read in one request, is within the bound.
  std::vector<std::string> all;
  for (const auto& d : node_parameter_descriptors()) all.push_back(d.name);
  reply = client->get(all, 3s);
  EXPECT_TRUE(reply.successful()) << reply.reason();
  EXPECT_EQ(reply.parameters().size(), all.size());
  // And a refused request leaves the service working.
  EXPECT_TRUE(client->set({{"circularity.threshold", 0.7}}, 3s).successful());
  EXPECT_DOUBLE_EQ(node->parameters().pipeline.circularity.threshold, 0.7);
}

}  // namespace
}  // namespace glassfuse::test
