// Loss as `record` reports it: frames lost to I/O are `not_written` (with the reason), apart from
// malformed ones; frames a node sent before the recorder's first are `missing` (the DataWriter's
// RTPS sequence number of the first sample received says how many). Both were measured wrong: a
// full disk gave "recorded 10 frames (20 malformed refused)", exit 0; a recorder started after
// 17 frames said "missing 0 (0.0 %)".
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include "FusedDepthPubSubTypes.h"
#include "dds/loopback.hpp"
#include "glassfuse/dds/writer.hpp"
#include "glassfuse/dds_tools/fused_recorder.hpp"
#include "glassfuse/io/dataset.hpp"
#include "io/fresh_folder.hpp"

namespace glassfuse::test {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

constexpr int kRecordLossDomain = 203;  // this file's own
const char* const kRecordLossTopic = "glassfuse/fused_depth";

msg::FusedDepth fused(uint64_t seq) {
  msg::FusedDepth m;
  m.header().seq(seq);
  m.header().stamp().sec(static_cast<int32_t>(seq + 1));
  m.width(8);
  m.height(6);
  m.encoding("16UC1");
  m.step(16);
  m.depth().assign(8 * 6 * 2, 0x10);
  m.glass_mask().assign(8 * 6, 0);
  return m;
}

bool wait_until(const std::function<bool()>& done, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= until) return false;
    std::this_thread::sleep_for(5ms);
  }
  return true;
}

TEST(RecordLoss, FramesSentBeforeTheFirstReceivedAreMissing) {
  dds::Participant node(loopback_options(kRecordLossDomain));
  dds::Participant ground(loopback_options(kRecordLossDomain));
  dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType> writer(node, kRecordLossTopic, "fused_writer");
  for (uint64_t seq = 0; seq < 17; ++seq) writer.write(fused(seq));  // nobody listens yet
  const fs::path out = fresh_folder("record_loss_late") / "result";
  dds_tools::FusedRecorder recorder(ground, kRecordLossTopic, out.string());
  ASSERT_TRUE(recorder.wait_for_publisher(5s));
  ASSERT_TRUE(wait_until([&] { return writer.matched() > 0; }, 5s));
  for (uint64_t seq = 17; seq < 27; ++seq) {
    writer.write(fused(seq));
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(recorder.wait_for(10, 5s));
  recorder.close();
  const auto loss = recorder.loss();
  EXPECT_EQ(loss.received, 10u);
  EXPECT_EQ(loss.before_first, 17u);
  EXPECT_EQ(loss.missing, 17u);
  EXPECT_NE(dds_tools::describe_loss(loss).find("missing 17 (63.0 %)"), std::string::npos) << dds_tools::describe_loss(loss);
}

TEST(RecordLoss, FramesLostToIoAreNotWrittenNotMalformed) {
  dds::Participant node(loopback_options(kRecordLossDomain + 1));
  dds::Participant ground(loopback_options(kRecordLossDomain + 1));
  dds::Writer<msg::FusedDepth, msg::FusedDepthPubSubType> writer(node, kRecordLossTopic, "fused_writer");
  const fs::path out = fresh_folder("record_loss_io") / "result";
  dds_tools::FusedRecorder recorder(ground, kRecordLossTopic, out.string());
  ASSERT_TRUE(recorder.wait_for_publisher(5s));
  ASSERT_TRUE(wait_until([&] { return writer.matched() > 0; }, 5s));
  for (uint64_t seq = 0; seq < 5; ++seq) writer.write(fused(seq));
  ASSERT_TRUE(recorder.wait_for(5, 5s));
  fs::remove_all(out / "fused");  // the disk goes away under the recorder (as a full one would fail)
  for (uint64_t seq = 5; seq < 10; ++seq) {
    writer.write(fused(seq));
    std::this_thread::sleep_for(2ms);
  }
  ASSERT_TRUE(wait_until([&] { return recorder.recorded() + recorder.not_written() + recorder.refused() >= 10; }, 5s));
  recorder.close();
  EXPECT_EQ(recorder.recorded(), 5u);
  EXPECT_EQ(recorder.refused(), 0u);
  EXPECT_EQ(recorder.not_written(), 5u);
  EXPECT_NE(recorder.not_written_reason().find("fused"), std::string::npos) << recorder.not_written_reason();
  std::ifstream rows(out / "frames.csv");
  size_t lines = 0;
  for (std::string line; std::getline(rows, line);) ++lines;
  EXPECT_EQ(lines, 6u);  // the header and the 5 frames written: no row without its files
}

}  // namespace
}  // namespace glassfuse::test
