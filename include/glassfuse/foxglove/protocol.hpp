#pragma once
// The Foxglove WebSocket protocol `foxglove.websocket.v1` (github.com/foxglove/ws-protocol, docs/spec.md):
// the messages a server sends, built as the text or binary frames that go on the wire, and the
// client's requests parsed into plain structs. No sockets here, so every message is testable alone.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace glassfuse::foxglove {

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";
inline constexpr uint8_t kMessageDataOpcode = 0x01;  // binary: opcode, subscription id u32 LE, log time u64 LE ns, payload
inline constexpr size_t kMessageDataHeaderBytes = 1 + 4 + 8;

using ChannelId = uint32_t;
using SubscriptionId = uint32_t;

struct Channel {
  std::string topic;
  std::string encoding;         // "cdr" (ROS 2), "json", ...
  std::string schema_name;      // "sensor_msgs/msg/Image"
  std::string schema;           // the ros2msg text for cdr
  std::string schema_encoding;  // "ros2msg"; empty: deduced from the encoding by the client
};

// A parameter value as the protocol carries it; monostate is "not set". Arrays are not supported
// (glassfuse's parameters are scalars, parameter_table.hpp).
using ParameterValue = std::variant<std::monostate, bool, int64_t, double, std::string>;
struct Parameter {
  std::string name;
  ParameterValue value;
};

enum class StatusLevel : int { kInfo = 0, kWarning = 1, kError = 2 };

// Server -> client, text frames (JSON).
std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::map<std::string, std::string>& metadata, const std::string& session_id);
std::string advertise_json(const std::vector<std::pair<ChannelId, Channel>>& channels);
std::string unadvertise_json(const std::vector<ChannelId>& ids);
std::string status_json(StatusLevel level, const std::string& message);
// A double is sent with "type": "float64", so a client keeps 2.0 a double and not an integer.
std::string parameter_values_json(const std::vector<Parameter>& parameters, const std::optional<std::string>& id);

// Server -> client, binary frame: Message Data.
std::string message_data_frame(SubscriptionId subscription, uint64_t log_time_ns, const uint8_t* payload, size_t size);

// Client -> server. Each request the server supports, or an error that names what was wrong.
struct SubscribeRequest {
  std::vector<std::pair<SubscriptionId, ChannelId>> subscriptions;
};
struct UnsubscribeRequest {
  std::vector<SubscriptionId> subscription_ids;
};
struct GetParametersRequest {
  std::vector<std::string> names;  // empty: all
  std::optional<std::string> id;
};
struct SetParametersRequest {
  std::vector<Parameter> parameters;
  std::optional<std::string> id;
};
struct SubscribeParameterUpdatesRequest {
  std::vector<std::string> names;  // empty: all
};
struct UnsubscribeParameterUpdatesRequest {
  std::vector<std::string> names;  // empty: all
};
struct RequestError {
  std::string message;  // for a status message to the client
};
using ClientRequest = std::variant<SubscribeRequest, UnsubscribeRequest, GetParametersRequest, SetParametersRequest,
                                   SubscribeParameterUpdatesRequest, UnsubscribeParameterUpdatesRequest, RequestError>;

// Parses one text frame from a client; never throws (bad JSON, a missing or mistyped field, an
// unsupported op such as client publishing: a RequestError saying so).
ClientRequest parse_client_request(const std::string& text);

}  // namespace glassfuse::foxglove
