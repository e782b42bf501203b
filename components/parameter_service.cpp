#include "glassfuse/components/parameter_service.hpp"

#include <algorithm>

#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/components/parameter_messages.hpp"
#include "glassfuse/errors.hpp"
#include "glassfuse/nearest_name.hpp"

namespace glassfuse {

namespace {

// A name or prefix ("speckle", "speckle.") selects itself and everything under it.
bool selected(const std::string& name, const std::vector<std::string>& prefixes) {
  if (prefixes.empty()) return true;
  for (const auto& p : prefixes) {
    if (name == p || name.rfind(p.back() == '.' ? p : p + ".", 0) == 0) return true;
  }
  return false;
}

// What a caller sent, as a reply may show it: at most kMaxEchoChars characters, control characters
// as '?' (a reply is printed on an operator's terminal).
std::string shown(const std::string& text) {
  std::string out = text.substr(0, ParameterService::kMaxEchoChars);
  for (char& c : out) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  }
  if (text.size() > ParameterService::kMaxEchoChars) out += "... (" + std::to_string(text.size()) + " characters)";
  return out;
}

// Every string of the request, for the echo check and the size bound.
std::vector<const std::string*> caller_strings(const msg::ParameterRequest& request) {
  std::vector<const std::string*> all{&request.node(), &request.client_id()};
  for (const auto& n : request.names()) all.push_back(&n);
  for (const auto& p : request.parameters()) {
    all.push_back(&p.name());
    all.push_back(&p.value().string_value());
  }
  return all;
}

size_t request_bytes(const msg::ParameterRequest& request) {
  size_t bytes = 0;
  for (const std::string* s : caller_strings(request)) bytes += s->size();
  return bytes;
}

// A refusal names what was refused; what the caller sent appears in it only as shown() shows it.
std::string without_long_echoes(std::string reason, const msg::ParameterRequest& request) {
  for (const std::string* s : caller_strings(request)) {
    const std::string safe = shown(*s);
    if (s->empty() || safe == *s) continue;
    for (size_t at = reason.find(*s); at != std::string::npos; at = reason.find(*s, at + safe.size())) {
      reason.replace(at, s->size(), safe);
    }
  }
  return reason;
}

}  // namespace

// "speckle.r_inn: no such parameter; did you mean 'speckle.r_in'?", over this node's names.
std::string ParameterService::no_such_parameter(const std::string& name) const {
  std::vector<std::string> names;
  for (const auto& d : *table_.descriptors) names.push_back(d.name);
  return name + ": no such parameter" + did_you_mean(name, names);
}

ParameterService::ParameterService(std::string fqn, ParameterTableAccess table, ParameterReplyWriter& replies,
                                   ParameterEventWriter& events)
    : fqn_(std::move(fqn)), table_(std::move(table)), replies_(replies), events_(events) {}

void ParameterService::serve(const msg::ParameterRequest& request) {
  if (!request.node().empty() && fully_qualified_node_name("", request.node()) != fqn_) return;  // another node's
  const std::string key = request.client_id() + "#" + std::to_string(request.request_id());
  const auto cached = answered_.find(request.client_id());
  if (cached != answered_.end() && cached->second.first == key) {
    replies_.write(cached->second.second);  // a client's retry: answer again, do not apply twice
    return;
  }
  msg::ParameterReply reply;
  reply.node(fqn_);
  reply.client_id(shown(request.client_id()));
  reply.request_id(request.request_id());
  reply.successful(true);
  const size_t bytes = request_bytes(request);
  const size_t items = request.names().size() + request.parameters().size();
  if (bytes > kMaxRequestBytes || items > kMaxRequestItems) {
    // Refused before anything in it is looked at; the reply repeats none of it.
    reply.successful(false);
    reply.reason("request refused: " + std::to_string(bytes) + " bytes in " + std::to_string(items) +
                 " names/values (at most " + std::to_string(kMaxRequestBytes) + " bytes and " +
                 std::to_string(kMaxRequestItems) + " items)");
    ++refused_oversized_;
    replies_.write(reply);
    return;
  }
  switch (request.operation()) {
    case msg::PARAM_LIST: list(request, reply); break;
    case msg::PARAM_GET: get(request, reply); break;
    case msg::PARAM_SET: set(request, reply); break;
    case msg::PARAM_DESCRIBE: describe(request, reply); break;
    default:
      reply.successful(false);
      reply.reason("unknown operation " + std::to_string(request.operation()));
  }
  if (!reply.successful()) reply.reason(without_long_echoes(reply.reason(), request));
  replies_.write(reply);
  // Bounded: a caller inventing client ids cannot grow the node's memory (the oldest entry goes).
  if (answered_.size() >= kMaxRememberedClients && answered_.count(request.client_id()) == 0) {
    answered_.erase(answered_order_.front());
    answered_order_.pop_front();
  }
  if (answered_.count(request.client_id()) == 0) answered_order_.push_back(request.client_id());
  answered_[request.client_id()] = {key, reply};
}

bool ParameterService::known_name(const std::string& name) const {
  return std::any_of(table_.descriptors->begin(), table_.descriptors->end(),
                     [&name](const ParameterDescriptor& d) { return d.name == name; });
}

// True if `prefix` names a parameter or a group of them ("speckle").
bool ParameterService::known(const std::string& prefix) const {
  for (const auto& d : *table_.descriptors) {
    if (selected(d.name, {prefix})) return true;
  }
  return false;
}

void ParameterService::list(const msg::ParameterRequest& request, msg::ParameterReply& reply) const {
  for (const auto& d : *table_.descriptors) {
    if (selected(d.name, request.names())) reply.names().push_back(d.name);
  }
}

void ParameterService::get(const msg::ParameterRequest& request, msg::ParameterReply& reply) const {
  const auto& descriptors = *table_.descriptors;
  for (const auto& name : request.names()) {
    msg::Parameter p;
    p.name(shown(name));
    const bool exists = std::any_of(descriptors.begin(), descriptors.end(),
                                    [&name](const ParameterDescriptor& d) { return d.name == name; });
    if (exists) {
      p.value(param_messages::to_message(table_.get(name)));
    } else {
      reply.successful(false);
      reply.reason(no_such_parameter(name));
    }
    reply.parameters().push_back(p);
  }
}

void ParameterService::describe(const msg::ParameterRequest& request, msg::ParameterReply& reply) const {
  for (const auto& d : *table_.descriptors) {
    if (selected(d.name, request.names())) reply.descriptors().push_back(param_messages::to_message(d));
  }
  for (const auto& name : request.names()) {
    if (!known(name)) {
      reply.successful(false);
      reply.reason(no_such_parameter(name));
    }
  }
}

void ParameterService::set(const msg::ParameterRequest& request, msg::ParameterReply& reply) {
  std::vector<ParameterAssignment> batch;
  for (const auto& p : request.parameters()) {
    const auto value = param_messages::from_message(p.value());
    if (!value) {
      reply.successful(false);
      reply.reason(p.name() + ": no value (type " + std::to_string(p.value().type()) + ")");
      return;
    }
    batch.push_back({p.name(), *value});
    if (!known_name(p.name())) {
      reply.successful(false);
      reply.reason(no_such_parameter(p.name()));
      return;
    }
  }
  std::vector<std::pair<std::string, ParameterValue>> changed;
  try {
    changed = table_.set(batch);
  } catch (const ParameterError& e) {
    reply.successful(false);
    reply.reason(e.what());
    return;
  }
  msg::ParameterEvent event;
  event.header().stamp(msg_conversion::to_time(msg_conversion::wall_clock_ns()));
  event.header().seq(++event_seq_);
  event.node(fqn_);
  for (const auto& [name, value] : changed) {
    msg::Parameter p;
    p.name(name);
    p.value(param_messages::to_message(value));
    event.changed().push_back(p);
    reply.parameters().push_back(p);
  }
  if (!event.changed().empty()) events_.write(event);
}

}  // namespace glassfuse
