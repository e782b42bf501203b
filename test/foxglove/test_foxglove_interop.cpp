// `glassfuse foxglove` against an independent client (tools/foxglove-check: @foxglove/ws-protocol
// with @foxglove/rosmsg2-serialization, installed by scripts/install-deps), fed by a replayed
// flight: the node, the bridge and the replay as processes on loopback DDS (domains 187, 189, 194), the
// WebSocket on 127.0.0.1. A second client subscribes to everything and never reads.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <regex>
#include <set>

#include "glassfuse/occupancy/occupancy_parameters.hpp"
#include "glassfuse/io/map_file.hpp"
#include "support/child_process.hpp"

namespace glassfuse {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;
constexpr int kInteropDomain = 187;
constexpr int kInteropRawDomain = 189;
constexpr int kInteropSecureDomain = 194;

// A port nothing listens on now (the kernel's choice for port 0, released again).
int interop_free_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  ::close(fd);
  return ntohs(addr.sin_port);
}

// The channels every bridge advertises (compressed or raw stream), with their encoding and schema.
const std::map<std::string, std::pair<std::string, std::string>>& interop_channels() {
  static const std::map<std::string, std::pair<std::string, std::string>> channels = {
      {"/glassfuse/fused_depth", {"cdr", "sensor_msgs/msg/Image"}},
      {"/glassfuse/glass_mask", {"cdr", "sensor_msgs/msg/Image"}},
      {"/tof/pose", {"cdr", "geometry_msgs/msg/PoseStamped"}},
      {"/glassfuse/pane_map/json", {"json", "glassfuse.GlassMap"}},
      {"/glassfuse/diagnostics", {"json", "glassfuse.Diagnostics"}},
      {"/glassfuse/bridge", {"json", "glassfuse.BridgeStatus"}},
      {"/glassfuse/bridge/frames", {"json", "glassfuse.BridgeFrameTiming"}},
      {"/glassfuse/detections", {"cdr", "glassfuse_msgs/msg/GlassDetections"}},
      {"/tf", {"cdr", "tf2_msgs/msg/TFMessage"}},
      {"/glassfuse/pane_map", {"cdr", "visualization_msgs/msg/MarkerArray"}},
      {"/sonar/cone", {"cdr", "visualization_msgs/msg/Marker"}},
      {"/diagnostics", {"cdr", "diagnostic_msgs/msg/DiagnosticArray"}}};
  return channels;
}

// Each expected channel advertised with its schema, at least one message, none undecodable.
void interop_expect_channels(const json& channels, const std::map<std::string, std::pair<std::string, std::string>>& expected) {
  for (const auto& [topic, e] : expected) {
    ASSERT_TRUE(channels.contains(topic)) << topic << " not advertised: " << channels.dump();
    EXPECT_EQ(channels[topic]["encoding"], e.first) << topic;
    EXPECT_EQ(channels[topic]["schemaName"], e.second) << topic;
    EXPECT_EQ(channels[topic]["decodeErrors"], 0) << topic;
    EXPECT_GT(channels[topic]["count"].get<int>(), 0) << topic;
  }
}

// The checker prints one JSON line last.
json interop_summary(const std::string& out) {
  return json::parse(out.substr(out.rfind("\n{") == std::string::npos ? 0 : out.rfind("\n{") + 1));
}

// The bridge's last line: frames from DDS, superseded, other samples dropped, slow-client drops.
std::smatch interop_bridge_counts(const std::string& bridge_out) {
  std::smatch m;
  std::regex_search(bridge_out, m, std::regex(R"(foxglove: (\d+) frames from DDS .*, (\d+) superseded, (\d+) other samples dropped, .* (\d+) messages dropped for slow clients)"));
  return m;
}

// The test's own folder under the test temp dir, emptied of an earlier run's files.
fs::path interop_fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// 600 s: under CI's ASan build, with the other interop test simulating beside it, simulating 90
// frames took more than 300 s (60 frames: ~200 s); 4 s in the plain build.
int interop_run(const std::vector<std::string>& args, const std::string& log) {
  test::ChildProcess p(args, log);
  return p.wait_exit(std::chrono::seconds(600));
}

TEST(FoxgloveInterop, AnIndependentClientDecodesEveryChannelOfAReplayedFlightAndSetsAParameter) {
  const fs::path dir = interop_fresh_dir("foxglove_interop");
  const std::string sim = (dir / "sim").string(), res = (dir / "res").string();
  // 90 frames: a window of 50 complete ones that starts within the first 30, with slack.
  ASSERT_EQ(interop_run({GLASSFUSE_CLI, "simulate", std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/vicon_handheld.yaml",
                         "--frames", "90", "--out", sim}, (dir / "simulate.log").string()), 0);
  ASSERT_EQ(interop_run({GLASSFUSE_CLI, "process", sim, "--out", res}, (dir / "process.log").string()), 0);

  const std::string domain = std::to_string(kInteropDomain);
  const std::string port = std::to_string(interop_free_port());
  test::ChildProcess node({GLASSFUSE_CLI, "node", "--localhost", "--domain", domain}, (dir / "node.log").string());
  ASSERT_TRUE(node.wait_for_output("node /glassfuse on domain", std::chrono::seconds(20))) << node.output();
  test::ChildProcess bridge({GLASSFUSE_CLI, "foxglove", "--localhost", "--domain", domain, "--port", port},
                            (dir / "bridge.log").string());
  ASSERT_TRUE(bridge.wait_for_output("serving ws://127.0.0.1:" + port, std::chrono::seconds(20))) << bridge.output();
  test::ChildProcess check({GLASSFUSE_NODE, GLASSFUSE_FOXGLOVE_CHECK, "ws://127.0.0.1:" + port, "--frames", "50",
                            "--set", "speckle.r_in=12", "--stalled-client", "--timeout", "100"},
                           (dir / "check.log").string());
  std::this_thread::sleep_for(std::chrono::seconds(3));  // DDS discovery: node, bridge, replay
  ASSERT_EQ(interop_run({GLASSFUSE_CLI, "replay", sim, "--localhost", "--domain", domain}, (dir / "replay.log").string()), 0);
  ASSERT_EQ(check.wait_exit(std::chrono::seconds(100)), 0) << check.output();
  ASSERT_EQ(bridge.stop(std::chrono::seconds(10)), 0) << bridge.output();

  const json summary = interop_summary(check.output());
  EXPECT_TRUE(summary["errors"].empty()) << summary["errors"].dump();
  EXPECT_EQ(summary["serverInfo"]["capabilities"], json::array({"parameters", "parametersSubscribe"}));

  // Every advertised channel, its schema, and every message of it decoded.
  const auto& channels = summary["channels"];
  ASSERT_NO_FATAL_FAILURE(interop_expect_channels(channels, interop_channels()));
  // No mapper ran: no occupancy channels.
  EXPECT_FALSE(channels.contains("/glassfuse/occupancy")) << channels.dump();
  EXPECT_FALSE(channels.contains("/glassfuse/octomap")) << channels.dump();
  // Node publish -> client from the writer's time the bridge sent per frame: every frame has it.
  EXPECT_GE(summary["nodePublishMs"]["toClient"]["count"].get<int>(), 50) << summary["nodePublishMs"].dump();
  EXPECT_GT(summary["nodePublishMs"]["toClient"]["p50"].get<double>(), 0) << summary["nodePublishMs"].dump();
  // 50 consecutive frames at least, each with its mask, detections, pose and exactly one transform of
  // the same stamp.
  const auto& stamps = summary["stamps"];
  const std::vector<std::string> fused = stamps["/glassfuse/fused_depth"];
  const std::set<std::string> masks(stamps["/glassfuse/glass_mask"].begin(), stamps["/glassfuse/glass_mask"].end());
  const std::set<std::string> poses(stamps["/tof/pose"].begin(), stamps["/tof/pose"].end());
  const std::set<std::string> detections(stamps["/glassfuse/detections"].begin(), stamps["/glassfuse/detections"].end());
  const std::vector<std::string> transforms = stamps["/tf"];
  // The replay's poses reach the bridge once it discovered the replay, which may be a few frames
  // after the node did: the first window of 50 consecutive frames that has everything counts.
  auto complete = [&](const std::string& stamp) {
    return masks.count(stamp) && poses.count(stamp) && detections.count(stamp) &&
           std::count(transforms.begin(), transforms.end(), stamp) == 1;
  };
  ASSERT_GE(fused.size(), 50u);
  size_t start = 0, run = 0;
  for (size_t i = 0; i < fused.size() && run < 50; ++i) {
    run = complete(fused[i]) ? run + 1 : 0;
    if (run == 1) start = i;
  }
  EXPECT_EQ(run, 50u) << "no 50 consecutive frames with mask, detections, pose and one transform each";
  EXPECT_LE(start, 30u) << "the first complete frame came late";
  EXPECT_EQ(channels["/tf"]["last"]["transforms"][0]["child_frame_id"], "tof");
  EXPECT_EQ(channels["/tf"]["last"]["transforms"][0]["header"]["frame_id"], "world");
  const json last_fused = channels["/glassfuse/fused_depth"]["last"];
  EXPECT_EQ(last_fused["encoding"], "16UC1");
  EXPECT_EQ(last_fused["header"]["frame_id"], "tof");
  EXPECT_EQ(channels["/glassfuse/glass_mask"]["last"]["encoding"], "mono8");

  // The pane map: the panes of the offline result's map.yaml (the same pipeline over the same frames).
  const io::MapFile offline = io::read_map_file(res + "/map.yaml");
  const json live = channels["/glassfuse/pane_map/json"]["last"];
  size_t live_confirmed = 0;
  for (const auto& p : live["panes"]) live_confirmed += p["confirmed"].get<bool>() ? 1 : 0;
  size_t offline_confirmed = 0;
  for (const auto& p : offline.panes) offline_confirmed += p.confirmed ? 1 : 0;
  EXPECT_GT(offline_confirmed, 0u);
  EXPECT_EQ(live_confirmed, offline_confirmed) << live.dump();
  // The 3D panel's pane map: one translucent polygon (TRIANGLE_LIST) per pane of map.yaml, by id.
  std::set<int> offline_ids, drawn_ids;
  for (const auto& p : offline.panes) {
    if (p.confirmed) offline_ids.insert(static_cast<int>(p.id));
  }
  for (const auto& m : channels["/glassfuse/pane_map"]["last"]["markers"]) {
    if (m["type"] == 11) drawn_ids.insert(m["id"].get<int>());
  }
  EXPECT_EQ(drawn_ids, offline_ids);

  // The parameter round trip, then the node's own `param get`.
  EXPECT_EQ(summary["parameters"]["set"][0]["name"], "speckle.r_in");
  EXPECT_EQ(summary["parameters"]["set"][0]["value"], 12);
  EXPECT_NE(summary["parameters"]["before"][0]["value"], 12);
  test::ChildProcess get({GLASSFUSE_CLI, "param", "get", "speckle.r_in", "--localhost", "--domain", domain},
                         (dir / "param.log").string());
  ASSERT_EQ(get.wait_exit(std::chrono::seconds(30)), 0) << get.output();
  EXPECT_NE(get.output().find("speckle.r_in = 12"), std::string::npos) << get.output();

  // The stalled client lost frames; the reading one got every frame the bridge took from DDS, less
  // those a newer frame superseded before the bridge's worker took them (newest wins), and the
  // bridge's worker dropped no pose, map or diagnostics.
  const std::string bridge_out = bridge.output();
  const std::smatch m = interop_bridge_counts(bridge_out);
  ASSERT_FALSE(m.empty()) << bridge_out;
  EXPECT_EQ(channels["/glassfuse/fused_depth"]["count"].get<int>(), std::stoi(m[1]) - std::stoi(m[2])) << bridge_out;
  EXPECT_EQ(std::stoi(m[3]), 0) << bridge_out;
  EXPECT_GT(std::stoi(m[4]), 0) << bridge_out;
  node.stop(std::chrono::seconds(10));
}

// The raw FusedDepth stream (--raw) and a mapper: the same channels as on the compressed stream,
// every frame the bridge took from DDS delivered, and the mapper's occupancy on the channels record
// --mcap writes it to (/glassfuse/occupancy, /glassfuse/octomap), advertised once a map came, so
// docs/foxglove/layout.json finds every topic it shows.
TEST(FoxgloveInterop, TheRawStreamCarriesTheSameChannelsAndAMappersOccupancyIsServed) {
  const fs::path dir = interop_fresh_dir("foxglove_interop_raw");
  const std::string sim = (dir / "sim").string();
  ASSERT_EQ(interop_run({GLASSFUSE_CLI, "simulate", std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/vicon_handheld.yaml",
                         "--frames", "60", "--out", sim}, (dir / "simulate.log").string()), 0);
  const std::string domain = std::to_string(kInteropRawDomain);
  const std::string port = std::to_string(interop_free_port());
  test::ChildProcess node({GLASSFUSE_CLI, "node", "--localhost", "--domain", domain}, (dir / "node.log").string());
  ASSERT_TRUE(node.wait_for_output("node /glassfuse on domain", std::chrono::seconds(20))) << node.output();
  test::ChildProcess mapper({GLASSFUSE_CLI, "mapper", "--localhost", "--domain", domain}, (dir / "mapper.log").string());
  ASSERT_TRUE(mapper.wait_for_output("on domain", std::chrono::seconds(20))) << mapper.output();
  test::ChildProcess bridge({GLASSFUSE_CLI, "foxglove", "--raw", "--localhost", "--domain", domain, "--port", port},
                            (dir / "bridge.log").string());
  ASSERT_TRUE(bridge.wait_for_output("serving ws://127.0.0.1:" + port + " (domain " + domain + ", raw stream)",
                                     std::chrono::seconds(20))) << bridge.output();
  const std::string layout = (fs::path(GLASSFUSE_FOXGLOVE_CHECK).parent_path() / "../../docs/foxglove/layout.json").string();
  test::ChildProcess check({GLASSFUSE_NODE, GLASSFUSE_FOXGLOVE_CHECK, "ws://127.0.0.1:" + port, "--frames", "30",
                            "--timeout", "100", "--layout", layout},
                           (dir / "check.log").string());
  std::this_thread::sleep_for(std::chrono::seconds(3));  // DDS discovery: node, mapper, bridge, replay
  ASSERT_EQ(interop_run({GLASSFUSE_CLI, "replay", sim, "--localhost", "--domain", domain}, (dir / "replay.log").string()), 0);
  ASSERT_EQ(check.wait_exit(std::chrono::seconds(100)), 0) << check.output();
  ASSERT_EQ(bridge.stop(std::chrono::seconds(10)), 0) << bridge.output();

  const json summary = interop_summary(check.output());
  EXPECT_TRUE(summary["errors"].empty()) << summary["errors"].dump();
  EXPECT_EQ(summary["serverInfo"]["metadata"]["stream"], "raw");
  const auto& channels = summary["channels"];
  auto expected = interop_channels();
  expected["/glassfuse/occupancy"] = {"cdr", "visualization_msgs/msg/MarkerArray"};
  expected["/glassfuse/octomap"] = {"cdr", "octomap_msgs/msg/Octomap"};
  ASSERT_NO_FATAL_FAILURE(interop_expect_channels(channels, expected));
  const std::string bridge_out = bridge.output();
  const std::smatch m = interop_bridge_counts(bridge_out);
  ASSERT_FALSE(m.empty()) << bridge_out;
  EXPECT_EQ(channels["/glassfuse/fused_depth"]["count"].get<int>(), std::stoi(m[1]) - std::stoi(m[2])) << bridge_out;
  EXPECT_GE(channels["/glassfuse/fused_depth"]["count"].get<int>(), 30);
  EXPECT_EQ(channels["/glassfuse/fused_depth"]["last"]["encoding"], "16UC1");

  // The occupancy as the layout's 3D panel draws it: DELETEALL, then one CUBE_LIST of voxels of
  // the mapper's (default) resolution in the world frame; and the octree as octomap_msgs has it.
  const double resolution = occupancy::OccupancyParams{}.resolution_m;
  const json markers = channels["/glassfuse/occupancy"]["last"]["markers"];
  ASSERT_EQ(markers.size(), 2u) << markers.dump().substr(0, 2000);
  EXPECT_EQ(markers[0]["action"], 3);  // DELETEALL
  EXPECT_EQ(markers[1]["type"], 6);    // CUBE_LIST
  EXPECT_EQ(markers[1]["header"]["frame_id"], "world");
  EXPECT_DOUBLE_EQ(markers[1]["scale"]["x"].get<double>(), resolution);
  EXPECT_GT(markers[1]["points"].size(), 100u);
  EXPECT_EQ(markers[1]["points"].size(), markers[1]["colors"].size());
  const json octree = channels["/glassfuse/octomap"]["last"];
  EXPECT_EQ(octree["id"], "OcTree");
  EXPECT_EQ(octree["binary"], true);
  EXPECT_DOUBLE_EQ(octree["resolution"].get<double>(), resolution);
  EXPECT_EQ(octree["header"]["frame_id"], "world");
  // The octree's stamp is within the flight's frames: the map was live, not from an earlier run.
  const std::vector<std::string> fused = summary["stamps"]["/glassfuse/fused_depth"];
  const std::vector<std::string> octree_stamps = summary["stamps"]["/glassfuse/octomap"];
  ASSERT_FALSE(octree_stamps.empty());
  ASSERT_FALSE(fused.empty());
  EXPECT_GE(std::stoull(octree_stamps.back()), std::stoull(fused.front())) << octree_stamps.back();
  EXPECT_LE(std::stoull(octree_stamps.back()), std::stoull(fused.back())) << octree_stamps.back();
  // docs/foxglove/layout.json opens the live bridge: every topic its panels read is advertised.
  EXPECT_EQ(summary["layout"]["missing"], json::array()) << summary["layout"].dump();
  EXPECT_GE(summary["layout"]["topics"].size(), 6u) << summary["layout"].dump();
  mapper.stop(std::chrono::seconds(10));
  node.stop(std::chrono::seconds(10));
}

// DDS-Security (docs/security.md): the bridge's parameters capability follows its enclave's role.
// A `ground` bridge is granted no parameter service: it offers no parameters capability, a client's
// get and set come back as error statuses, and the node's value stays; an `operator` bridge sets it.
// No frames: the node runs secured without sensors, the parameters are the point.
TEST(FoxgloveInterop, UnderDdsSecurityAGroundBridgeRefusesParameterSetsAndAnOperatorBridgeSetsThem) {
  const fs::path dir = interop_fresh_dir("foxglove_interop_secure");
  const std::string ks = (dir / "keystore").string();
  ASSERT_EQ(interop_run({GLASSFUSE_CLI, "security", "create-keystore", ks}, (dir / "keystore.log").string()), 0);
  for (const auto& [enclave, role] : std::vector<std::pair<std::string, std::string>>{
           {"/onboard", "onboard"}, {"/ground", "ground"}, {"/operator", "operator"}}) {
    ASSERT_EQ(interop_run({GLASSFUSE_CLI, "security", "create-enclave", ks, enclave, "--role", role},
                          (dir / "enclave.log").string()), 0) << enclave;
  }
  const std::string domain = std::to_string(kInteropSecureDomain);
  auto secured = [&](std::vector<std::string> args, const std::string& enclave) {
    args.insert(args.end(), {"--localhost", "--domain", domain, "--keystore", ks, "--enclave", enclave});
    return args;
  };
  test::ChildProcess node(secured({GLASSFUSE_CLI, "node"}, "/onboard"), (dir / "node.log").string());
  ASSERT_TRUE(node.wait_for_output("node /glassfuse on domain", std::chrono::seconds(20))) << node.output();
  auto param_get = [&]() {
    // 20 s: a secured discovery on this loaded 2-core machine took more than param's default 5 s once.
    test::ChildProcess get(secured({GLASSFUSE_CLI, "param", "get", "speckle.r_in", "--timeout", "20"}, "/operator"),
                           (dir / "param.log").string());
    EXPECT_EQ(get.wait_exit(std::chrono::seconds(30)), 0) << get.output();
    return get.output();
  };
  const std::string before = param_get();
  ASSERT_EQ(before.find("speckle.r_in = 12"), std::string::npos) << before;
  ASSERT_NE(before.find("speckle.r_in = "), std::string::npos) << before;

  // One bridge and one client setting speckle.r_in=12; the client's summary and the bridge's output.
  auto bridge_and_set = [&](const std::string& enclave) {
    const std::string port = std::to_string(interop_free_port());
    // A parameter timeout of 20 s: the secured match with the node's service may still be under way.
    test::ChildProcess bridge(secured({GLASSFUSE_CLI, "foxglove", "--port", port, "--parameter-timeout", "20"}, enclave),
                              (dir / ("bridge" + enclave.substr(1) + ".log")).string());
    EXPECT_TRUE(bridge.wait_for_output("serving ws://127.0.0.1:" + port, std::chrono::seconds(30))) << bridge.output();
    std::this_thread::sleep_for(std::chrono::seconds(3));  // the secured matches with the node (handshakes)
    test::ChildProcess check({GLASSFUSE_NODE, GLASSFUSE_FOXGLOVE_CHECK, "ws://127.0.0.1:" + port, "--frames", "0",
                              "--idle", "1", "--set", "speckle.r_in=12", "--timeout", "60"},
                             (dir / ("check" + enclave.substr(1) + ".log")).string());
    EXPECT_EQ(check.wait_exit(std::chrono::seconds(90)), 0) << check.output();
    EXPECT_EQ(bridge.stop(std::chrono::seconds(10)), 0) << bridge.output();
    return std::pair{interop_summary(check.output()), bridge.output()};
  };

  const auto [ground, ground_out] = bridge_and_set("/ground");
  EXPECT_TRUE(ground["errors"].empty()) << ground["errors"].dump();
  EXPECT_EQ(ground["serverInfo"]["capabilities"], json::array()) << ground["serverInfo"].dump();
  EXPECT_NE(ground_out.find("foxglove: no parameters capability ("), std::string::npos) << ground_out;
  EXPECT_NE(ground_out.find("foxglove: no camera pose ("), std::string::npos) << ground_out;
  EXPECT_FALSE(ground["channels"].contains("/tof/pose")) << ground["channels"].dump();
  EXPECT_FALSE(ground["channels"].contains("/tf")) << ground["channels"].dump();
  EXPECT_TRUE(ground["channels"].contains("/glassfuse/fused_depth")) << ground["channels"].dump();
  std::set<std::string> refusals;
  for (const auto& st : ground["statuses"]) {
    if (st["level"] == 2) refusals.insert(st["message"].get<std::string>());
  }
  EXPECT_EQ(refusals, (std::set<std::string>{"getParameters: this server has no parameters capability",
                                             "setParameters: this server has no parameters capability"}))
      << ground["statuses"].dump();
  EXPECT_FALSE(ground["parameters"].contains("set")) << ground["parameters"].dump();
  const std::string after_ground = param_get();
  EXPECT_EQ(after_ground, before) << "the ground bridge changed the node's value";

  const auto [op, op_out] = bridge_and_set("/operator");
  EXPECT_TRUE(op["errors"].empty()) << op["errors"].dump();
  EXPECT_EQ(op["serverInfo"]["capabilities"], json::array({"parameters", "parametersSubscribe"}));
  EXPECT_EQ(op["parameters"]["set"][0]["name"], "speckle.r_in") << op.dump().substr(0, 2000);
  EXPECT_EQ(op["parameters"]["set"][0]["value"], 12);
  EXPECT_NE(param_get().find("speckle.r_in = 12"), std::string::npos);
  node.stop(std::chrono::seconds(10));
}

}  // namespace
}  // namespace glassfuse

namespace glassfuse {
namespace {

TEST(FoxgloveCommand, APortInUseOrABadAddressExitsOneSayingWhy) {
  const fs::path dir = fs::path(::testing::TempDir()) / "foxglove_refusals";
  fs::create_directories(dir);
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0);
  ASSERT_EQ(::listen(fd, 1), 0);
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  const std::string port = std::to_string(ntohs(addr.sin_port));
  const std::string domain = std::to_string(kInteropDomain);
  test::ChildProcess busy({GLASSFUSE_CLI, "foxglove", "--localhost", "--domain", domain, "--port", port, "--duration", "5"},
                          (dir / "busy.log").string());
  EXPECT_EQ(busy.wait_exit(std::chrono::seconds(30)), 1) << busy.output();
  EXPECT_NE(busy.output().find("foxglove: cannot listen on 127.0.0.1:" + port + ": "), std::string::npos) << busy.output();
  ::close(fd);
  test::ChildProcess bad({GLASSFUSE_CLI, "foxglove", "--localhost", "--domain", domain, "--address", "ground-station",
                          "--duration", "5"},
                         (dir / "bad.log").string());
  EXPECT_EQ(bad.wait_exit(std::chrono::seconds(30)), 1) << bad.output();
  EXPECT_NE(bad.output().find("--address 'ground-station' is not an IP address"), std::string::npos) << bad.output();
}

}  // namespace
}  // namespace glassfuse
