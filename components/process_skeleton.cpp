#include "glassfuse/components/process_skeleton.hpp"

#include "glassfuse/components/message_conversion.hpp"

namespace glassfuse {

ProcessParticipant::ProcessParticipant(dds::Participant* shared, const dds::TransportOptions& transport) {
  if (shared == nullptr) owned_ = std::make_unique<dds::Participant>(transport);
  participant_ = shared != nullptr ? shared : owned_.get();
}

ProcessServices::ProcessServices(dds::Participant& participant, std::string fqn, const ServiceTopics& topics,
                                 std::optional<ParameterTableAccess> table)
    : participant_(participant),
      fqn_(std::move(fqn)),
      request_topic_(topics.parameter_request),
      diagnostics_writer_(participant, topics.diagnostics, "service_writer") {
  if (!table) return;
  reply_writer_ = std::make_unique<ParameterReplyWriter>(participant, topics.parameter_reply, "service_writer");
  event_writer_ = std::make_unique<ParameterEventWriter>(participant, topics.parameter_events, "service_writer");
  parameter_service_ = std::make_unique<ParameterService>(fqn_, std::move(*table), *reply_writer_, *event_writer_);
}

ProcessServices::~ProcessServices() { stop_listening(); }

void ProcessServices::listen(std::function<void(msg::ParameterRequest&&)> on_request) {
  if (!parameter_service_) return;  // nothing to answer with
  request_reader_ = std::make_unique<ParameterRequestReader>(participant_, request_topic_, "service_reader",
                                                             std::move(on_request));
}

void ProcessServices::stop_listening() { request_reader_.reset(); }

void ProcessServices::serve(const msg::ParameterRequest& request) {
  if (parameter_service_) parameter_service_->serve(request);
}

bool ProcessServices::write_diagnostics(msg::Diagnostics& d) {
  d.header().stamp(msg_conversion::to_time(msg_conversion::wall_clock_ns()));
  d.header().seq(++diagnostics_seq_);
  d.node(fqn_);
  return diagnostics_writer_.write(d);
}

unsigned long long ProcessServices::requests_lost() const { return request_reader_ ? request_reader_->lost() : 0; }

unsigned long long ProcessServices::requests_rejected() const {
  return request_reader_ ? request_reader_->rejected() : 0;
}

}  // namespace glassfuse
