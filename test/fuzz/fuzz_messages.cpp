// libFuzzer: a DDS message as it arrives (CDR bytes), deserialized with the generated type and
// converted as the node and the tools do. Compiled once per message (FUZZ_MESSAGE_* picks it).
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <cstring>

#include "DepthFramePubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "ParameterPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/node_parameters.hpp"
#include "glassfuse/components/parameter_messages.hpp"
#include "glassfuse/errors.hpp"
#include "glassfuse/pipeline.hpp"

namespace {

using namespace glassfuse;

template <class PubSubType, class Message>
bool deserialize(const uint8_t* data, size_t size, Message& out) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(size));
  if (size > 0) std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {
    return false;  // Fast CDR throws NotEnoughMemoryException on truncated input; the reader drops it
  }
}

void depth_frame(const uint8_t* data, size_t size) {
  msg::DepthFrame frame;
  if (!deserialize<msg::DepthFramePubSubType>(data, size, frame)) return;
  if (msg_conversion::exceeds_size_limit(frame, 1280, 960)) {
    msg_conversion::release_buffers(frame);
    return;
  }
  const auto check = msg_conversion::view_depth_frame(frame);
  // Small frames go through the whole pipeline, as the node would run them (any depth values).
  if (!check.view || check.view->depth.total() > 64 * 64) return;
  static Pipeline pipeline(make_preset("preset3"));
  try {
    const PipelineResult& result = pipeline.process(*check.view, std::nullopt);
    msg::FusedDepth fused;
    msg_conversion::fill_fused_depth(frame, result, 0, fused);
  } catch (const InputError&) {
  }
}

void range(const uint8_t* data, size_t size) {
  msg::Range r;
  if (deserialize<msg::RangePubSubType>(data, size, r)) msg_conversion::read_range(r);
}

void fused_depth(const uint8_t* data, size_t size) {
  msg::FusedDepth fused;
  if (!deserialize<msg::FusedDepthPubSubType>(data, size, fused)) return;
  cv::Mat depth_mm, mask;
  std::string reason;
  msg_conversion::read_fused_depth(fused, depth_mm, mask, reason);
}

void parameter_request(const uint8_t* data, size_t size) {
  msg::ParameterRequest request;
  if (!deserialize<msg::ParameterRequestPubSubType>(data, size, request)) return;
  std::vector<ParameterAssignment> batch;
  for (const auto& p : request.parameters()) {
    if (const auto value = param_messages::from_message(p.value())) batch.push_back({p.name(), *value});
  }
  try {
    apply_node_parameters(NodeParameters{}, batch, ReadOnly::kRefuse);
  } catch (const ParameterError&) {
  }
  for (const auto& name : request.names()) {
    try {
      get_node_parameter(NodeParameters{}, name);
    } catch (const ParameterError&) {
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
#if defined(FUZZ_MESSAGE_DEPTH_FRAME)
  depth_frame(data, size);
#elif defined(FUZZ_MESSAGE_RANGE)
  range(data, size);
#elif defined(FUZZ_MESSAGE_FUSED_DEPTH)
  fused_depth(data, size);
#elif defined(FUZZ_MESSAGE_PARAMETER_REQUEST)
  parameter_request(data, size);
#else
#error "define one FUZZ_MESSAGE_*"
#endif
  return 0;
}
