#pragma once
// The parameter service a component runs on its worker thread (rcl_interfaces style): answers
// list / get / set / describe requests addressed to it, answers a client's retry again without
// applying it twice, and publishes a ParameterEvent for what a set changed. The component supplies
// its table (descriptors, get, an atomic batch set); the service knows nothing of the parameters.
// A remote caller learns nothing it did not send (docs/security.md): a request above a size bound is
// refused unread, a refusal repeats at most kMaxEchoChars characters of any name or value.
#include <deque>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "ParameterPubSubTypes.h"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/parameter_table.hpp"

namespace glassfuse {

using ParameterReplyWriter = dds::Writer<msg::ParameterReply, msg::ParameterReplyPubSubType>;
using ParameterEventWriter = dds::Writer<msg::ParameterEvent, msg::ParameterEventPubSubType>;

struct ParameterTableAccess {
  const std::vector<ParameterDescriptor>* descriptors = nullptr;  // a static table, in a stable order
  // The current value of a parameter the descriptors name.
  std::function<ParameterValue(const std::string& name)> get;
  // Applies the batch as a whole or throws ParameterError; returns the changed names and new values.
  std::function<std::vector<std::pair<std::string, ParameterValue>>(const std::vector<ParameterAssignment>&)> set;
};

class ParameterService {
 public:
  // `fqn`: the component's fully qualified name ("/glassfuse"); requests for other nodes are ignored.
  ParameterService(std::string fqn, ParameterTableAccess table, ParameterReplyWriter& replies,
                   ParameterEventWriter& events);

  void serve(const msg::ParameterRequest& request);

  // Bounds on what a caller sends: all names, string values and ids together, and their count.
  // The node's longest legitimate request (every parameter in one set) is under 8 KiB.
  static constexpr size_t kMaxRequestBytes = 16 * 1024;
  static constexpr size_t kMaxRequestItems = 256;
  static constexpr size_t kMaxEchoChars = 200;
  static constexpr size_t kMaxRememberedClients = 64;  // retries answered from the cache

  // Requests refused for their size since start.
  uint64_t refused_oversized() const { return refused_oversized_; }

 private:
  bool known(const std::string& prefix) const;
  bool known_name(const std::string& name) const;
  std::string no_such_parameter(const std::string& name) const;
  void list(const msg::ParameterRequest& request, msg::ParameterReply& reply) const;
  void get(const msg::ParameterRequest& request, msg::ParameterReply& reply) const;
  void describe(const msg::ParameterRequest& request, msg::ParameterReply& reply) const;
  void set(const msg::ParameterRequest& request, msg::ParameterReply& reply);

  const std::string fqn_;
  ParameterTableAccess table_;
  ParameterReplyWriter& replies_;
  ParameterEventWriter& events_;
  uint64_t event_seq_ = 0;
  std::map<std::string, std::pair<std::string, msg::ParameterReply>> answered_;  // client -> last reply
  std::deque<std::string> answered_order_;  // clients in the order first answered, for the bound
  uint64_t refused_oversized_ = 0;
};

}  // namespace glassfuse
