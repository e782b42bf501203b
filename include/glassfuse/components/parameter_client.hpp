#pragma once
// The client side of the node's parameter service: one request, one reply, bounded waits. Used by
// `glassfuse param` and the tests.
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "Parameter.h"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/dds/error.hpp"

namespace glassfuse {

namespace dds {
class Participant;
}

class ParameterClient {
 public:
  // `node`: the node's fully qualified name ("/glassfuse"). Topics as the node's defaults unless given.
  ParameterClient(dds::Participant& participant, const std::string& node,
                  const ComponentParameters& topics = ComponentParameters{}, const std::string& node_namespace = "");
  ~ParameterClient();

  // Waits until the node's request reader and reply writer are matched; false on timeout.
  bool wait_for_service(std::chrono::milliseconds timeout);

  // The node's reply; throws dds::DdsError if none arrives within `timeout` (request resent every 250 ms).
  msg::ParameterReply list(const std::vector<std::string>& prefixes, std::chrono::milliseconds timeout);
  msg::ParameterReply get(const std::vector<std::string>& names, std::chrono::milliseconds timeout);
  msg::ParameterReply set(const std::vector<ParameterAssignment>& batch, std::chrono::milliseconds timeout);
  msg::ParameterReply describe(const std::vector<std::string>& names, std::chrono::milliseconds timeout);

 private:
  msg::ParameterReply call(msg::ParameterRequest request, std::chrono::milliseconds timeout);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace glassfuse
