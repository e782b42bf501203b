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
  reply.client_id(request.client_id());
  reply.request_id(request.request_id());
  reply.successful(true);
  switch (request.operation()) {
    case msg::PARAM_LIST: list(request, reply); break;
    case msg::PARAM_GET: get(request, reply); break;
    case msg::PARAM_SET: set(request, reply); break;
    case msg::PARAM_DESCRIBE: describe(request, reply); break;
    default:
      reply.successful(false);
      reply.reason("unknown operation " + std::to_string(request.operation()));
  }
  replies_.write(reply);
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
    p.name(name);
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
