// Writes the message seeds of the fuzz corpus (test/fuzz/corpus/<target>/): valid CDR of each
// message kind, so the fuzzers start from what the node really receives. Run by `scripts/fuzz --seeds`.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "DepthFramePubSubTypes.h"
#include "FusedDepthPubSubTypes.h"
#include "ParameterPubSubTypes.h"
#include "RangePubSubTypes.h"
#include "glassfuse/components/message_conversion.hpp"
#include "glassfuse/components/parameter_messages.hpp"

namespace fs = std::filesystem;
using namespace glassfuse;

template <class PubSubType, class Message>
void write_seed(const fs::path& dir, const std::string& name, Message message) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&message)());
  if (!type.serialize(&message, &payload)) throw std::runtime_error("cannot serialize " + name);
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary).write(reinterpret_cast<const char*>(payload.data), payload.length);
}

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds CORPUS_DIR\n");
    return 2;
  }
  const fs::path corpus(argv[1]);
  for (int encoding = 0; encoding < 2; ++encoding) {
    cv::Mat depth(12, 16, encoding == 0 ? CV_16UC1 : CV_32FC1, cv::Scalar(encoding == 0 ? 1500 : 1.5));
    depth(cv::Rect(4, 3, 6, 5)).setTo(0);
    msg::DepthFrame frame;
    msg_conversion::fill_depth_frame(depth, {12, 12, 7.5, 5.5}, 1700000000000000000LL, 42, "tof", frame);
    write_seed<msg::DepthFramePubSubType>(corpus / "depth_frame", encoding == 0 ? "mm16" : "m32", frame);
    // With the optional amplitude plane (mono16, the depth's size), so its checks are reached.
    cv::Mat amplitude(12, 16, CV_16UC1, cv::Scalar(900));
    amplitude(cv::Rect(6, 4, 3, 3)).setTo(65535);
    msg::DepthFrame with_amplitude;
    msg_conversion::fill_depth_frame(depth, {12, 12, 7.5, 5.5}, 1700000000000000000LL, 43, "tof", with_amplitude, amplitude);
    write_seed<msg::DepthFramePubSubType>(corpus / "depth_frame", encoding == 0 ? "mm16_amplitude" : "m32_amplitude",
                                          with_amplitude);
    msg::FusedDepth fused;
    fused.header(frame.header());
    fused.width(16);
    fused.height(12);
    fused.encoding(frame.encoding());
    fused.step(frame.step());
    fused.depth(frame.data());
    fused.glass_mask().assign(16 * 12, 255);
    fused.detections().resize(1);
    write_seed<msg::FusedDepthPubSubType>(corpus / "fused_depth", encoding == 0 ? "mm16" : "m32", fused);
  }
  msg::Range range;
  range.min_range(0.15f);
  range.max_range(6.45f);
  range.field_of_view(0.35f);
  range.range(2.0f);
  write_seed<msg::RangePubSubType>(corpus / "range", "two_metres", range);
  msg::ParameterRequest request;
  request.node("/glassfuse");
  request.operation(2);
  msg::Parameter p;
  p.name("speckle.r_in");
  p.value(param_messages::to_message(ParameterValue(int64_t{12})));
  request.parameters().push_back(p);
  p.name("preset");
  p.value(param_messages::to_message(ParameterValue(std::string("preset1"))));
  request.parameters().push_back(p);
  request.names().push_back("input.max_width");
  write_seed<msg::ParameterRequestPubSubType>(corpus / "parameter_request", "set_two", request);
  return 0;
}
