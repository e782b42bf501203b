#include "glassfuse/foxglove/protocol.hpp"

#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

namespace glassfuse::foxglove {

namespace {

using nlohmann::json;

// Invalid UTF-8 in a name or a schema would make dump() throw: replace it instead, the frame still goes out.
std::string protocol_dump(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json protocol_value_json(const ParameterValue& value) {
  return std::visit(
      [](const auto& v) -> json {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, std::monostate>) {
          return nullptr;
        } else {
          return v;
        }
      },
      value);
}

// A JSON value of a setParameters entry; false with `error` for arrays, objects and byte arrays.
bool protocol_value_from(const json& j, const std::string& type, ParameterValue& out, std::string& error) {
  if (type == "byte_array" || type == "float64_array") {
    error = "parameter type '" + type + "' is not supported (glassfuse parameters are scalars)";
    return false;
  }
  if (j.is_null()) {
    out = std::monostate{};
  } else if (j.is_boolean()) {
    out = j.get<bool>();
  } else if (j.is_number_integer() && type != "float64") {
    if (j.is_number_unsigned() && j.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
      error = "integer value out of range";
      return false;
    }
    out = j.get<int64_t>();
  } else if (j.is_number()) {
    out = j.get<double>();
  } else if (j.is_string()) {
    if (type == "float64") {
      error = "a float64 parameter needs a number";
      return false;
    }
    out = j.get<std::string>();
  } else {
    error = "arrays and objects are not supported as parameter values";
    return false;
  }
  return true;
}

std::vector<std::string> protocol_names(const json& j, const char* field) {
  std::vector<std::string> names;
  const auto it = j.find(field);
  if (it == j.end() || it->is_null()) return names;
  if (!it->is_array()) throw std::invalid_argument(std::string("'") + field + "' must be an array of strings");
  for (const auto& n : *it) {
    if (!n.is_string()) throw std::invalid_argument(std::string("'") + field + "' must be an array of strings");
    names.push_back(n.get<std::string>());
  }
  return names;
}

std::optional<std::string> protocol_id(const json& j) {
  const auto it = j.find("id");
  if (it == j.end() || it->is_null()) return std::nullopt;
  if (!it->is_string()) throw std::invalid_argument("'id' must be a string");
  return it->get<std::string>();
}

uint32_t protocol_u32(const json& j, const char* field) {
  const auto it = j.find(field);
  if (it == j.end() || !it->is_number_integer() || it->get<int64_t>() < 0 ||
      it->get<int64_t>() > static_cast<int64_t>(std::numeric_limits<uint32_t>::max())) {
    throw std::invalid_argument(std::string("'") + field + "' must be an integer in [0, 2^32)");
  }
  return static_cast<uint32_t>(it->get<int64_t>());
}

const json& protocol_array(const json& j, const char* field) {
  const auto it = j.find(field);
  if (it == j.end() || !it->is_array()) throw std::invalid_argument(std::string("'") + field + "' must be an array");
  return *it;
}

}  // namespace

std::string server_info_json(const std::string& name, const std::vector<std::string>& capabilities,
                             const std::map<std::string, std::string>& metadata, const std::string& session_id) {
  json j = {{"op", "serverInfo"}, {"name", name}, {"capabilities", capabilities}, {"sessionId", session_id}};
  j["metadata"] = json::object();
  for (const auto& [k, v] : metadata) j["metadata"][k] = v;
  return protocol_dump(j);
}

std::string advertise_json(const std::vector<std::pair<ChannelId, Channel>>& channels) {
  json list = json::array();
  for (const auto& [id, c] : channels) {
    json entry = {{"id", id}, {"topic", c.topic}, {"encoding", c.encoding}, {"schemaName", c.schema_name},
                  {"schema", c.schema}};
    if (!c.schema_encoding.empty()) entry["schemaEncoding"] = c.schema_encoding;
    list.push_back(std::move(entry));
  }
  return protocol_dump({{"op", "advertise"}, {"channels", list}});
}

std::string unadvertise_json(const std::vector<ChannelId>& ids) {
  return protocol_dump({{"op", "unadvertise"}, {"channelIds", ids}});
}

std::string status_json(StatusLevel level, const std::string& message) {
  return protocol_dump({{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}});
}

std::string parameter_values_json(const std::vector<Parameter>& parameters, const std::optional<std::string>& id) {
  json list = json::array();
  for (const auto& p : parameters) {
    json entry = {{"name", p.name}, {"value", protocol_value_json(p.value)}};
    if (std::holds_alternative<double>(p.value)) entry["type"] = "float64";
    list.push_back(std::move(entry));
  }
  json j = {{"op", "parameterValues"}, {"parameters", list}};
  if (id) j["id"] = *id;
  return protocol_dump(j);
}

std::string message_data_frame(SubscriptionId subscription, uint64_t log_time_ns, const uint8_t* payload, size_t size) {
  std::string frame(kMessageDataHeaderBytes + size, '\0');
  frame[0] = static_cast<char>(kMessageDataOpcode);
  for (int i = 0; i < 4; ++i) frame[1 + i] = static_cast<char>((subscription >> (8 * i)) & 0xff);
  for (int i = 0; i < 8; ++i) frame[5 + i] = static_cast<char>((log_time_ns >> (8 * i)) & 0xff);
  if (size > 0) std::memcpy(&frame[kMessageDataHeaderBytes], payload, size);
  return frame;
}

ClientRequest parse_client_request(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return RequestError{std::string("not JSON: ") + e.what()};
  }
  if (!j.is_object()) return RequestError{"a text message must be a JSON object"};
  const auto op_it = j.find("op");
  if (op_it == j.end() || !op_it->is_string()) return RequestError{"a text message needs a string field 'op'"};
  const std::string op = op_it->get<std::string>();
  try {
    if (op == "subscribe") {
      SubscribeRequest r;
      for (const auto& s : protocol_array(j, "subscriptions")) {
        if (!s.is_object()) throw std::invalid_argument("each subscription must be an object");
        r.subscriptions.emplace_back(protocol_u32(s, "id"), protocol_u32(s, "channelId"));
      }
      return r;
    }
    if (op == "unsubscribe") {
      UnsubscribeRequest r;
      for (const auto& s : protocol_array(j, "subscriptionIds")) {
        if (!s.is_number_integer() || s.get<int64_t>() < 0 ||
            s.get<int64_t>() > static_cast<int64_t>(std::numeric_limits<uint32_t>::max())) {
          throw std::invalid_argument("'subscriptionIds' must hold integers in [0, 2^32)");
        }
        r.subscription_ids.push_back(static_cast<uint32_t>(s.get<int64_t>()));
      }
      return r;
    }
    if (op == "getParameters") return GetParametersRequest{protocol_names(j, "parameterNames"), protocol_id(j)};
    if (op == "setParameters") {
      SetParametersRequest r;
      r.id = protocol_id(j);
      for (const auto& p : protocol_array(j, "parameters")) {
        if (!p.is_object() || !p.contains("name") || !p["name"].is_string()) {
          throw std::invalid_argument("each parameter needs a string 'name'");
        }
        const std::string type = p.contains("type") && p["type"].is_string() ? p["type"].get<std::string>() : "";
        Parameter parameter{p["name"].get<std::string>(), std::monostate{}};
        std::string error;
        if (!protocol_value_from(p.contains("value") ? p["value"] : json(nullptr), type, parameter.value, error)) {
          throw std::invalid_argument(parameter.name + ": " + error);
        }
        r.parameters.push_back(std::move(parameter));
      }
      return r;
    }
    if (op == "subscribeParameterUpdates") return SubscribeParameterUpdatesRequest{protocol_names(j, "parameterNames")};
    if (op == "unsubscribeParameterUpdates") return UnsubscribeParameterUpdatesRequest{protocol_names(j, "parameterNames")};
    if (op == "advertise" || op == "unadvertise") {
      return RequestError{"'" + op + "': this server does not accept client channels (no clientPublish capability)"};
    }
    return RequestError{"unsupported op '" + op + "'"};
  } catch (const std::exception& e) {
    return RequestError{"'" + op + "': " + e.what()};
  }
}

}  // namespace glassfuse::foxglove
