// The node refuses frames above input.max_width/max_height as "too_large" before copying them,
// and its memory returns to its steady state afterwards (an 8192x8192 32FC1 frame used to take
// the node to 2.7 GB and leave it at 1.9 GB).
#include "component/component_fixture.hpp"
#include "support/resident_memory.hpp"

namespace glassfuse::test {
namespace {

TEST_F(ComponentTest, FramesAboveTheSizeLimitAreRefusedAsTooLargeAndTheirMemoryFreed) {
  start(135);
  const cv::Mat depth = pane_frame_mm();
  send(depth, kFramePeriodNs, 0);  // steady state: one VGA frame through every stage
  ASSERT_EQ(fused.wait_for(1, 5s), 1u);
  [[maybe_unused]] const double steady_mb = resident_mb();  // checked outside ASan only, below

  // 2048x2048 16UC1 (8 MiB, 4.4x VGA): through the pipeline it would grow every per-pixel buffer.
  const cv::Mat huge(2048, 2048, CV_16UC1, cv::Scalar(1500));
  uint64_t refused = 0;
  const auto until = std::chrono::steady_clock::now() + 10s;
  for (uint64_t seq = 1; refused < 3 && std::chrono::steady_clock::now() < until; ++seq) {
    ASSERT_TRUE(depth_writer->write(depth_message(huge, static_cast<int64_t>(seq) * kFramePeriodNs, seq)));
    std::this_thread::sleep_for(100ms);
    refused = count_of(node->diagnostics().rejected, "too_large");
  }
  ASSERT_GE(refused, 3u);
  send(depth, 100 * kFramePeriodNs, 100);  // a frame within the limits still goes through
  ASSERT_EQ(fused.wait_for(2, 5s), 2u);
  EXPECT_EQ(fused.messages()[1].header().seq(), 100u);
  const auto d = wait_until_accounted(2, 2s);  // frames_out counts after the publisher's write returns
  EXPECT_EQ(d.frames_out, 2u);
  EXPECT_EQ(count_of(d.rejected, "size_mismatch"), 0u);
  // The test's own writer keeps two 8 MiB samples and the transport a few payloads; the node's
  // pipeline buffers for a 4 Mpx frame alone would be over 100 MB. Under AddressSanitizer freed
  // memory stays in its quarantine (256 MB by default), so RSS cannot show it returned: the plain
  // build checks it (CI runs both).
#if !defined(GLASSFUSE_ASAN)
  EXPECT_LT(resident_mb() - steady_mb, 60.0) << "steady " << steady_mb << " MB, now " << resident_mb() << " MB";
#endif
}

TEST_F(ComponentTest, SizeLimitIsAParameter) {
  start(136, {{"input.max_width", int64_t{320}}, {"input.max_height", int64_t{240}}});
  send(pane_frame_mm(), kFramePeriodNs, 0);  // VGA is now too large
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (count_of(node->diagnostics().rejected, "too_large") == 0 && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_EQ(count_of(node->diagnostics().rejected, "too_large"), 1u);
  EXPECT_EQ(fused.wait_for(1, 300ms), 0u);
  EXPECT_EQ(std::get<int64_t>(get_node_parameter(node->parameters(), "input.max_width")), 320);
}

}  // namespace
}  // namespace glassfuse::test
