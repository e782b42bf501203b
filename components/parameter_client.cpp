#include "glassfuse/components/parameter_client.hpp"

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include "ParameterPubSubTypes.h"
#include "glassfuse/components/parameter_messages.hpp"
#include "glassfuse/dds/reader.hpp"
#include "glassfuse/dds/writer.hpp"

namespace glassfuse {

namespace {

std::string unique_client_id() {
  std::random_device device;
  return "client-" + std::to_string(device()) + "-" + std::to_string(device());
}

}  // namespace

struct ParameterClient::Impl {
  Impl(dds::Participant& participant, const std::string& node, const ComponentParameters& topics,
       const std::string& node_namespace)
      : node(fully_qualified_node_name("", node)), client_id(unique_client_id()) {
    auto name = [&](const std::string& t) { return namespaced_topic(node_namespace, t); };
    reader = std::make_unique<dds::Reader<msg::ParameterReply, msg::ParameterReplyPubSubType>>(
        participant, name(topics.parameter_reply_topic), "service_reader",
        [this](msg::ParameterReply&& reply) { on_reply(std::move(reply)); });
    writer = std::make_unique<dds::Writer<msg::ParameterRequest, msg::ParameterRequestPubSubType>>(
        participant, name(topics.parameter_request_topic), "service_writer");
  }

  void on_reply(msg::ParameterReply&& reply) {
    if (reply.client_id() != client_id) return;  // another client's answer
    std::lock_guard<std::mutex> lock(mutex);
    if (reply.request_id() != waiting_for) return;
    received = std::move(reply);
    arrived.notify_all();
  }

  const std::string node;
  const std::string client_id;
  std::unique_ptr<dds::Reader<msg::ParameterReply, msg::ParameterReplyPubSubType>> reader;
  std::unique_ptr<dds::Writer<msg::ParameterRequest, msg::ParameterRequestPubSubType>> writer;
  std::mutex mutex;
  std::condition_variable arrived;
  uint64_t next_id = 1;
  uint64_t waiting_for = 0;
  std::optional<msg::ParameterReply> received;
};

ParameterClient::ParameterClient(dds::Participant& participant, const std::string& node,
                                 const ComponentParameters& topics, const std::string& node_namespace)
    : impl_(std::make_unique<Impl>(participant, node, topics, node_namespace)) {}

ParameterClient::~ParameterClient() = default;

bool ParameterClient::wait_for_service(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  const bool writer = impl_->writer->wait_for_readers(1, timeout);
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
  return writer && impl_->reader->wait_for_writers(1, std::max(left, std::chrono::milliseconds(0)));
}

msg::ParameterReply ParameterClient::call(msg::ParameterRequest request, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  {
    std::lock_guard<std::mutex> lock(impl_->mutex);
    request.request_id(impl_->next_id++);
    impl_->waiting_for = request.request_id();
    impl_->received.reset();
  }
  request.node(impl_->node);
  request.client_id(impl_->client_id);
  // The node may match our reply reader a moment after we match its writer; resending is safe
  // because the node answers a repeated (client, request id) from its cache without applying twice.
  std::unique_lock<std::mutex> lock(impl_->mutex);
  while (true) {
    lock.unlock();
    impl_->writer->write(request);
    lock.lock();
    const auto slice = std::min(until, std::chrono::steady_clock::now() + std::chrono::milliseconds(250));
    if (impl_->arrived.wait_until(lock, slice, [&] { return impl_->received.has_value(); })) break;
    if (std::chrono::steady_clock::now() >= until) {
      throw dds::DdsError("no reply from node '" + impl_->node + "' within " + std::to_string(timeout.count()) + " ms");
    }
  }
  return std::move(*impl_->received);
}

msg::ParameterReply ParameterClient::list(const std::vector<std::string>& prefixes, std::chrono::milliseconds timeout) {
  msg::ParameterRequest r;
  r.operation(msg::PARAM_LIST);
  r.names(prefixes);
  return call(std::move(r), timeout);
}

msg::ParameterReply ParameterClient::get(const std::vector<std::string>& names, std::chrono::milliseconds timeout) {
  msg::ParameterRequest r;
  r.operation(msg::PARAM_GET);
  r.names(names);
  return call(std::move(r), timeout);
}

msg::ParameterReply ParameterClient::set(const std::vector<ParameterAssignment>& batch,
                                         std::chrono::milliseconds timeout) {
  msg::ParameterRequest r;
  r.operation(msg::PARAM_SET);
  for (const auto& a : batch) {
    msg::Parameter p;
    p.name(a.name);
    p.value(param_messages::to_message(a.value));
    r.parameters().push_back(p);
  }
  return call(std::move(r), timeout);
}

msg::ParameterReply ParameterClient::describe(const std::vector<std::string>& names,
                                              std::chrono::milliseconds timeout) {
  msg::ParameterRequest r;
  r.operation(msg::PARAM_DESCRIBE);
  r.names(names);
  return call(std::move(r), timeout);
}

}  // namespace glassfuse
