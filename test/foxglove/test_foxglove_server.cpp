// The Foxglove WebSocket server against a real websocketpp client on 127.0.0.1 (and, for the
// stalled client, a raw socket that finishes the handshake and then never reads).
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstring>

#include "foxglove/foxglove_test_client.hpp"
#include "glassfuse/foxglove/send_queue.hpp"
#include "glassfuse/foxglove/server.hpp"

namespace glassfuse::foxglove {
namespace {

using nlohmann::json;
using test::FoxgloveTestClient;

Channel image_channel(const std::string& topic = "/glassfuse/fused_depth/image") {
  return {topic, "cdr", "sensor_msgs/msg/Image", "std_msgs/Header header\nuint32 height\n", "ros2msg"};
}

// Server-side conditions change without a client message to wake a waiter: poll them (bounded).
bool server_reaches(const std::function<bool()>& done, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

ServerOptions any_port() {
  ServerOptions o;
  o.port = 0;
  return o;
}

uint32_t frame_u32(const std::string& f, size_t at) {
  uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<uint8_t>(f[at + i])) << (8 * i);
  return v;
}
uint64_t frame_u64(const std::string& f, size_t at) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= static_cast<uint64_t>(static_cast<uint8_t>(f[at + i])) << (8 * i);
  return v;
}

TEST(FoxgloveProtocol, MessageDataFrameIsOpcodeSubscriptionTimeLittleEndianThenPayload) {
  const uint8_t payload[3] = {7, 8, 9};
  const std::string f = message_data_frame(0x01020304u, 0x1122334455667788ull, payload, 3);
  ASSERT_EQ(f.size(), 16u);
  EXPECT_EQ(static_cast<uint8_t>(f[0]), 0x01);
  EXPECT_EQ(frame_u32(f, 1), 0x01020304u);
  EXPECT_EQ(static_cast<uint8_t>(f[1]), 0x04);  // little-endian: lowest byte first
  EXPECT_EQ(frame_u64(f, 5), 0x1122334455667788ull);
  EXPECT_EQ(f.substr(13), std::string("\x07\x08\x09"));
}

TEST(FoxgloveProtocol, RequestsThatAreNotUnderstoodBecomeErrorsNamingWhy) {
  auto error_of = [](const std::string& text) {
    const auto r = parse_client_request(text);
    return std::holds_alternative<RequestError>(r) ? std::get<RequestError>(r).message : std::string("(accepted)");
  };
  EXPECT_NE(error_of("{not json").find("not JSON"), std::string::npos);
  EXPECT_NE(error_of("[1,2]").find("JSON object"), std::string::npos);
  EXPECT_NE(error_of("{\"op\": 3}").find("'op'"), std::string::npos);
  EXPECT_NE(error_of("{\"op\": \"fly\"}").find("unsupported op 'fly'"), std::string::npos);
  EXPECT_NE(error_of("{\"op\": \"subscribe\", \"subscriptions\": [{\"id\": -1, \"channelId\": 1}]}").find("'id'"),
            std::string::npos);
  EXPECT_NE(error_of("{\"op\": \"subscribe\"}").find("'subscriptions'"), std::string::npos);
  EXPECT_NE(error_of("{\"op\": \"advertise\", \"channels\": []}").find("clientPublish"), std::string::npos);
  EXPECT_NE(error_of("{\"op\": \"setParameters\", \"parameters\": [{\"name\": \"a\", \"value\": [1]}]}").find("arrays"),
            std::string::npos);
  const auto set = parse_client_request(
      R"({"op": "setParameters", "id": "x", "parameters": [{"name": "i", "value": 3}, {"name": "d", "value": 3, "type": "float64"},
          {"name": "b", "value": true}, {"name": "s", "value": "preset2"}]})");
  ASSERT_TRUE(std::holds_alternative<SetParametersRequest>(set));
  const auto& p = std::get<SetParametersRequest>(set).parameters;
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(std::get<int64_t>(p[0].value), 3);
  EXPECT_EQ(std::get<double>(p[1].value), 3.0);  // "type": "float64" keeps an integral number a double
  EXPECT_EQ(std::get<bool>(p[2].value), true);
  EXPECT_EQ(std::get<std::string>(p[3].value), "preset2");
}

TEST(FoxgloveSendQueue, DropsTheOldestDataAndCountsItControlFirst) {
  SendQueue q(SendQueueLimits{3, 1000, 2});
  for (int i = 0; i < 5; ++i) q.push_data(std::make_shared<const std::string>(std::string(10, static_cast<char>('a' + i))));
  EXPECT_EQ(q.dropped(), 2u);
  q.push_control("c1");
  const auto first = q.pop();
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->binary);
  EXPECT_EQ(*first->bytes, "c1");
  EXPECT_EQ((*q.pop()->bytes)[0], 'c');  // a and b were dropped: the newest three remain
  EXPECT_EQ((*q.pop()->bytes)[0], 'd');
  EXPECT_EQ((*q.pop()->bytes)[0], 'e');
  EXPECT_FALSE(q.pop());
  // The byte bound: 400-byte frames in a 1000-byte queue keep two.
  for (int i = 0; i < 4; ++i) q.push_data(std::make_shared<const std::string>(std::string(400, 'x')));
  EXPECT_EQ(q.data_bytes(), 800u);
  EXPECT_EQ(q.dropped(), 4u);
  EXPECT_EQ(q.push_data(std::make_shared<const std::string>(std::string(1001, 'y'))), 1u);  // larger than the bound
  EXPECT_EQ(q.data_bytes(), 800u);
}

TEST(FoxgloveServer, NewClientsGetServerInfoAndEveryChannelAndLaterOnesAreAdvertised) {
  Server server(any_port());
  ASSERT_GT(server.port(), 0);
  const ChannelId depth = server.add_channel(image_channel());
  FoxgloveTestClient a(server.port());
  ASSERT_TRUE(a.wait_open());
  ASSERT_TRUE(a.wait_op("advertise"));
  const json info = a.ops("serverInfo").at(0);
  EXPECT_EQ(info["name"], "glassfuse");
  EXPECT_TRUE(info["capabilities"].empty());  // no parameter handlers given
  const json channel = a.ops("advertise").at(0)["channels"].at(0);
  EXPECT_EQ(channel["id"], depth);
  EXPECT_EQ(channel["topic"], "/glassfuse/fused_depth/image");
  EXPECT_EQ(channel["encoding"], "cdr");
  EXPECT_EQ(channel["schemaName"], "sensor_msgs/msg/Image");
  EXPECT_EQ(channel["schema"], "std_msgs/Header header\nuint32 height\n");
  EXPECT_EQ(channel["schemaEncoding"], "ros2msg");

  const ChannelId mask = server.add_channel(image_channel("/glassfuse/glass_mask"));
  ASSERT_TRUE(a.wait_op("advertise", 2));
  EXPECT_EQ(a.ops("advertise").at(1)["channels"].at(0)["id"], mask);
  FoxgloveTestClient b(server.port());  // joins later: both channels in its first advertise
  ASSERT_TRUE(b.wait_op("advertise"));
  EXPECT_EQ(b.ops("advertise").at(0)["channels"].size(), 2u);

  server.remove_channel(mask);
  ASSERT_TRUE(a.wait_op("unadvertise"));
  EXPECT_EQ(a.ops("unadvertise").at(0)["channelIds"], json::array({mask}));
  EXPECT_EQ(server.totals().clients_connected, 2u);
}

TEST(FoxgloveServer, SubscribersGetMessageDataWithTheirOwnSubscriptionIdOthersNothing) {
  Server server(any_port());
  const ChannelId depth = server.add_channel(image_channel());
  const ChannelId mask = server.add_channel(image_channel("/glassfuse/glass_mask"));
  FoxgloveTestClient a(server.port()), b(server.port());
  ASSERT_TRUE(a.wait_op("advertise"));
  ASSERT_TRUE(b.wait_op("advertise"));
  a.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 7}, {"channelId", depth}}}}});
  b.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 40}, {"channelId", mask}}}}});
  ASSERT_TRUE(server_reaches([&] { return server.has_subscribers(depth) && server.has_subscribers(mask); }));

  const std::vector<uint8_t> payload = {1, 2, 3, 4, 5};
  server.publish(depth, 1'700'000'000'123'456'789ull, payload.data(), payload.size());
  server.publish(mask, 42, payload.data(), 2);
  ASSERT_TRUE(a.wait([&] { return a.binary_count_locked() >= 1; }));
  ASSERT_TRUE(b.wait([&] { return b.binary_count_locked() >= 1; }));
  const std::string fa = a.binaries().at(0), fb = b.binaries().at(0);
  ASSERT_EQ(fa.size(), kMessageDataHeaderBytes + 5);
  EXPECT_EQ(fa[0], 0x01);
  EXPECT_EQ(frame_u32(fa, 1), 7u);
  EXPECT_EQ(frame_u64(fa, 5), 1'700'000'000'123'456'789ull);
  EXPECT_EQ(fa.substr(13), std::string("\x01\x02\x03\x04\x05"));
  EXPECT_EQ(frame_u32(fb, 1), 40u);
  EXPECT_EQ(frame_u64(fb, 5), 42u);
  EXPECT_EQ(fb.size(), kMessageDataHeaderBytes + 2);

  // Unsubscribed: nothing more, and a client leaving does not disturb the other.
  a.send({{"op", "unsubscribe"}, {"subscriptionIds", {7}}});
  ASSERT_TRUE(server_reaches([&] { return !server.has_subscribers(depth); }));
  server.publish(depth, 43, payload.data(), payload.size());
  server.publish(mask, 44, payload.data(), payload.size());
  ASSERT_TRUE(b.wait([&] { return b.binary_count_locked() >= 2; }));
  EXPECT_EQ(a.binaries().size(), 1u);
  EXPECT_EQ(server.clients().size(), 2u);
}

TEST(FoxgloveServer, BadClientMessagesGetAnErrorStatusAndTheConnectionGoesOn) {
  Server server(any_port());
  const ChannelId depth = server.add_channel(image_channel());
  FoxgloveTestClient a(server.port());
  ASSERT_TRUE(a.wait_op("advertise"));
  a.send_text("{not json");
  a.send_text("{\"op\": \"fly\"}");
  a.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", 999}}}}});
  a.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", depth}}}}});
  a.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", depth}}}}});  // id reused
  a.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 2}, {"channelId", depth}}}}});  // channel twice
  a.send({{"op", "unsubscribe"}, {"subscriptionIds", {5}}});
  a.send({{"op", "getParameters"}, {"parameterNames", json::array()}});                   // no capability
  a.send_binary(std::string("\x01\x00\x00\x00\x00", 5));                                 // client publish
  ASSERT_TRUE(a.wait_op("status", 8));
  const auto statuses = a.ops("status");
  for (const auto& s : statuses) EXPECT_EQ(s["level"], 2) << s.dump();
  EXPECT_NE(statuses[0]["message"].get<std::string>().find("not JSON"), std::string::npos);
  EXPECT_NE(statuses[1]["message"].get<std::string>().find("unsupported op 'fly'"), std::string::npos);
  EXPECT_NE(statuses[2]["message"].get<std::string>().find("no channel 999"), std::string::npos);
  EXPECT_NE(statuses[3]["message"].get<std::string>().find("already in use"), std::string::npos);
  EXPECT_NE(statuses[4]["message"].get<std::string>().find("already subscribed"), std::string::npos);
  EXPECT_NE(statuses[5]["message"].get<std::string>().find("no subscription 5"), std::string::npos);
  EXPECT_NE(statuses[6]["message"].get<std::string>().find("parameters capability"), std::string::npos);
  EXPECT_NE(statuses[7]["message"].get<std::string>().find("binary client messages"), std::string::npos);
  EXPECT_EQ(server.totals().bad_requests, 8u);
  // The one good subscription stands.
  const uint8_t byte = 9;
  server.publish(depth, 1, &byte, 1);
  ASSERT_TRUE(a.wait([&] { return a.binary_count_locked() >= 1; }));
  EXPECT_EQ(frame_u32(a.binaries().at(0), 1), 1u);
  EXPECT_FALSE(a.closed());
}

TEST(FoxgloveServer, AClientWithoutTheSubprotocolIsRefusedAndCounted) {
  Server server(any_port());
  FoxgloveTestClient a(server.port(), false);
  ASSERT_TRUE(server_reaches([&] { return server.totals().clients_refused == 1; }));
  EXPECT_FALSE(a.wait_open(std::chrono::milliseconds(500)));
  EXPECT_TRUE(server.clients().empty());
}

TEST(FoxgloveServer, ABusyAddressIsAClearError) {
  Server first(any_port());
  ServerOptions o;
  o.port = first.port();
  o.address = "127.0.0.1";
  try {
    Server second(o);
    FAIL() << "a second server on port " << o.port << " started";
  } catch (const ServerError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen on 127.0.0.1:" + std::to_string(o.port)), std::string::npos)
        << e.what();
  }
  o.address = "not-an-ip";
  EXPECT_THROW(Server{o}, ServerError);
}

TEST(FoxgloveServer, ParametersMapToTheHandlersAndChangesReachSubscribedClients) {
  std::mutex mutex;
  std::map<std::string, ParameterValue> values = {{"speckle.min_area", int64_t{12}}, {"sonar.max_age", 0.5}};
  ServerOptions o = any_port();
  o.parameters_subscribe = true;
  o.parameters.get = [&](const std::vector<std::string>& names) {
    std::lock_guard<std::mutex> lock(mutex);
    std::vector<Parameter> out;
    for (const auto& [n, v] : values) {
      if (names.empty() || std::find(names.begin(), names.end(), n) != names.end()) out.push_back({n, v});
    }
    return out;
  };
  o.parameters.set = [&](const std::vector<Parameter>& batch) {
    std::lock_guard<std::mutex> lock(mutex);
    for (const auto& p : batch) {
      if (!values.count(p.name)) throw std::runtime_error("unknown parameter '" + p.name + "'");
    }
    for (const auto& p : batch) values[p.name] = p.value;
    return batch;
  };
  Server server(o);
  FoxgloveTestClient a(server.port()), b(server.port());
  ASSERT_TRUE(a.wait_op("serverInfo"));
  ASSERT_TRUE(b.wait_op("serverInfo"));
  EXPECT_EQ(a.ops("serverInfo")[0]["capabilities"], json::array({"parameters", "parametersSubscribe"}));

  a.send({{"op", "getParameters"}, {"parameterNames", {"sonar.max_age"}}, {"id", "g1"}});
  ASSERT_TRUE(a.wait_op("parameterValues"));
  json reply = a.ops("parameterValues")[0];
  EXPECT_EQ(reply["id"], "g1");
  ASSERT_EQ(reply["parameters"].size(), 1u);
  EXPECT_EQ(reply["parameters"][0]["name"], "sonar.max_age");
  EXPECT_EQ(reply["parameters"][0]["value"], 0.5);
  EXPECT_EQ(reply["parameters"][0]["type"], "float64");

  b.send({{"op", "subscribeParameterUpdates"}, {"parameterNames", {"speckle.min_area"}}});
  a.send({{"op", "setParameters"}, {"parameters", {{{"name", "speckle.min_area"}, {"value", 20}}}}, {"id", "s1"}});
  ASSERT_TRUE(a.wait_op("parameterValues", 2));
  reply = a.ops("parameterValues")[1];
  EXPECT_EQ(reply["id"], "s1");
  EXPECT_EQ(reply["parameters"][0]["value"], 20);
  {
    std::lock_guard<std::mutex> lock(mutex);
    EXPECT_EQ(std::get<int64_t>(values["speckle.min_area"]), 20);
  }
  // The owner learns of the change (the node's parameter event) and passes it on: only b asked.
  server.publish_parameter_values({{"speckle.min_area", int64_t{20}}, {"sonar.max_age", 0.5}});
  ASSERT_TRUE(b.wait_op("parameterValues"));
  const json update = b.ops("parameterValues")[0];
  EXPECT_FALSE(update.contains("id"));
  ASSERT_EQ(update["parameters"].size(), 1u);
  EXPECT_EQ(update["parameters"][0]["name"], "speckle.min_area");

  a.send({{"op", "setParameters"}, {"parameters", {{{"name", "no.such"}, {"value", 1}}}}, {"id", "s2"}});
  ASSERT_TRUE(a.wait_op("status"));
  EXPECT_EQ(a.ops("status")[0]["level"], 2);
  EXPECT_EQ(a.ops("status")[0]["message"], "unknown parameter 'no.such'");
  EXPECT_EQ(a.ops("parameterValues").size(), 2u);
}

// A raw TCP client that completes the WebSocket handshake, subscribes, and never reads again.
class StalledSocketClient {
 public:
  StalledSocketClient(uint16_t port, ChannelId channel) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    const int small = 4096;  // a small receive window fills at once
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &small, sizeof small);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) throw std::runtime_error("connect");
    const std::string request = "GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                                "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";
    write_all(request);
    std::string response;
    char c;
    while (response.find("\r\n\r\n") == std::string::npos && ::read(fd_, &c, 1) == 1) response += c;
    if (response.find(" 101 ") == std::string::npos) throw std::runtime_error("handshake: " + response);
    const std::string subscribe =
        json{{"op", "subscribe"}, {"subscriptions", {{{"id", 1}, {"channelId", channel}}}}}.dump();
    // A masked text frame (clients must mask); a zero mask leaves the payload as it is.
    std::string frame;
    frame += static_cast<char>(0x81);
    frame += static_cast<char>(0x80 | subscribe.size());
    frame += std::string(4, '\0');
    frame += subscribe;
    write_all(frame);
  }
  ~StalledSocketClient() { ::close(fd_); }

 private:
  void write_all(const std::string& bytes) {
    if (::write(fd_, bytes.data(), bytes.size()) != static_cast<ssize_t>(bytes.size())) throw std::runtime_error("write");
  }
  int fd_ = -1;
};

TEST(FoxgloveServer, AClientThatNeverReadsLosesItsOldestFramesAndTheOtherGetsEveryOne) {
  ServerOptions o = any_port();
  o.queue = SendQueueLimits{8, 4u << 20, 64};
  o.socket_high_water = 256u << 10;
  Server server(o);
  const ChannelId depth = server.add_channel(image_channel());
  FoxgloveTestClient reader(server.port());
  ASSERT_TRUE(reader.wait_op("advertise"));
  reader.send({{"op", "subscribe"}, {"subscriptions", {{{"id", 3}, {"channelId", depth}}}}});
  StalledSocketClient stalled(server.port(), depth);
  ASSERT_TRUE(server_reaches([&] {
    const auto c = server.clients();
    return c.size() == 2 && c[0].subscriptions == 1 && c[1].subscriptions == 1;
  }));

  // 400 frames of 64 KiB (25 MiB) is more than the stalled client's socket buffers, its 256 KiB in
  // websocketpp and its 8-frame queue can hold; the reader keeps up (paced, 2 ms apart).
  const std::vector<uint8_t> payload(64u << 10, 0xab);
  constexpr int kFrames = 400;
  for (int i = 0; i < kFrames; ++i) {
    server.publish(depth, static_cast<uint64_t>(i), payload.data(), payload.size());
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  ASSERT_TRUE(reader.wait([&] { return reader.binary_count_locked() >= kFrames; }, std::chrono::seconds(20)))
      << reader.binaries().size() << " of " << kFrames;
  const auto frames = reader.binaries();
  for (int i = 0; i < kFrames; ++i) ASSERT_EQ(frame_u64(frames[i], 5), static_cast<uint64_t>(i));  // in order, none lost
  const auto clients = server.clients();
  ASSERT_EQ(clients.size(), 2u);
  EXPECT_EQ(clients[0].dropped, 0u);
  EXPECT_GT(clients[1].dropped, 0u);
  EXPECT_LT(clients[1].sent, static_cast<uint64_t>(kFrames));
  EXPECT_LE(clients[1].queued_bytes, o.queue.data_messages * (payload.size() + kMessageDataHeaderBytes));
  EXPECT_EQ(server.totals().dropped, clients[1].dropped);
}

}  // namespace
}  // namespace glassfuse::foxglove
