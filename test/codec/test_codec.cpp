// The radio link's codecs: bit-exact round trips, refusals of corrupt input, and the size of a
// compressed glass frame as the node would send it (simulated head-on pane, preset 1).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "glassfuse/codec/depth_codec.hpp"
#include "glassfuse/codec/mask_codec.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/sim/simulator.hpp"

namespace glassfuse::codec {
namespace {

std::vector<uint8_t> packed(const cv::Mat& m) {
  std::vector<uint8_t> out(m.total() * m.elemSize());
  const size_t row = static_cast<size_t>(m.cols) * m.elemSize();
  for (int y = 0; y < m.rows; ++y) std::memcpy(out.data() + row * static_cast<size_t>(y), m.ptr(y), row);
  return out;
}

TEST(DepthCodec, RoundTripsRandomWordsOfEverySizeBitForBit) {
  std::mt19937 rng(3);
  for (size_t bpp : {1u, 2u, 4u}) {
    const size_t w = 37, h = 23;
    std::vector<uint8_t> image(w * h * bpp);
    for (auto& b : image) b = static_cast<uint8_t>(rng());
    DepthCompressor compressor;
    DepthDecompressor decompressor;
    std::vector<uint8_t> compressed, back;
    std::string reason;
    compressor.compress(image.data(), w, h, w * bpp, bpp, compressed);
    ASSERT_TRUE(decompressor.decompress(compressed.data(), compressed.size(), w, h, bpp, back, reason)) << reason;
    EXPECT_EQ(back, image) << bpp << " B per pixel";
  }
}

TEST(DepthCodec, HonoursARowStrideLargerThanTheRow) {
  cv::Mat big(10, 20, CV_16UC1);
  cv::randu(big, 0, 5000);
  const cv::Mat roi = big(cv::Rect(3, 2, 11, 7));  // not continuous
  DepthCompressor compressor;
  DepthDecompressor decompressor;
  std::vector<uint8_t> compressed, back;
  std::string reason;
  compressor.compress(roi.data, 11, 7, roi.step, 2, compressed);
  ASSERT_TRUE(decompressor.decompress(compressed.data(), compressed.size(), 11, 7, 2, back, reason)) << reason;
  EXPECT_EQ(back, packed(roi));
}

TEST(DepthCodec, RefusesCorruptOrMissizedData) {
  std::vector<uint8_t> image(64 * 48 * 2, 7);
  DepthCompressor compressor;
  DepthDecompressor decompressor;
  std::vector<uint8_t> compressed, back;
  std::string reason;
  compressor.compress(image.data(), 64, 48, 128, 2, compressed);
  EXPECT_FALSE(decompressor.decompress(compressed.data(), compressed.size(), 64, 47, 2, back, reason));
  EXPECT_NE(reason.find("does not hold"), std::string::npos) << reason;
  std::vector<uint8_t> truncated(compressed.begin(), compressed.end() - 3);
  EXPECT_FALSE(decompressor.decompress(truncated.data(), truncated.size(), 64, 48, 2, back, reason));
  std::vector<uint8_t> garbage(100, 0xab);
  EXPECT_FALSE(decompressor.decompress(garbage.data(), garbage.size(), 64, 48, 2, back, reason));
  EXPECT_FALSE(decompressor.decompress(nullptr, 0, 64, 48, 2, back, reason));
}

TEST(MaskCodec, RoundTripsAndCodesAFewBoxesInAFewBytes) {
  cv::Mat mask = cv::Mat::zeros(480, 640, CV_8UC1);
  mask(cv::Rect(200, 140, 240, 200)).setTo(255);
  mask(cv::Rect(0, 0, 5, 1)).setTo(255);  // a run at the very start
  mask.at<uint8_t>(479, 639) = 255;       // and one at the very end
  std::vector<uint8_t> coded, back;
  std::string reason;
  EXPECT_EQ(encode_mask_rle(mask.data, mask.total(), coded), 0u);
  EXPECT_LT(coded.size(), 1000u);  // ~2 runs per row of the box
  ASSERT_TRUE(decode_mask_rle(coded.data(), coded.size(), mask.total(), back, reason)) << reason;
  EXPECT_EQ(back, packed(mask));
}

TEST(MaskCodec, CountsNonBinaryPixelsAndRefusesRunsThatDoNotAddUp) {
  const std::vector<uint8_t> mask = {0, 0, 7, 255, 0};
  std::vector<uint8_t> coded, back;
  std::string reason;
  EXPECT_EQ(encode_mask_rle(mask.data(), mask.size(), coded), 1u);
  ASSERT_TRUE(decode_mask_rle(coded.data(), coded.size(), mask.size(), back, reason));
  EXPECT_EQ(back, (std::vector<uint8_t>{0, 0, 255, 255, 0}));
  EXPECT_FALSE(decode_mask_rle(coded.data(), coded.size(), mask.size() + 1, back, reason));
  EXPECT_NE(reason.find("cover 5 of 6"), std::string::npos) << reason;
  EXPECT_FALSE(decode_mask_rle(coded.data(), coded.size(), mask.size() - 1, back, reason));
  const std::vector<uint8_t> cut = {0x80};  // a varint that never ends
  EXPECT_FALSE(decode_mask_rle(cut.data(), cut.size(), 5, back, reason));
}

// What the compressed topic carries for a glass frame: fused depth (pane filled) and its mask.
TEST(FrameCompression, AFusedGlassFrameIsAtMost150KBAndComesBackExactly) {
  const sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/head_on_clear.yaml");
  const sim::Simulator simulator(scenario);
  const auto sonar = simulator.sonar();
  Pipeline pipeline(make_preset("preset1"));
  DepthCompressor compressor;
  DepthDecompressor decompressor;
  size_t glass_frames = 0, largest = 0;
  for (int i = 20; i < 28; ++i) {
    const sim::SimulatedFrame f = simulator.render(i);
    SonarReading reading;
    for (const auto& s : sonar) {
      if (s.stamp_ns <= f.stamp_ns) reading.range_m = s.range_m;
    }
    reading.stamp_ns = f.stamp_ns;
    const PipelineResult& r = pipeline.process({f.depth_mm, simulator.intrinsics(), f.stamp_ns}, reading);
    if (r.detections.empty()) continue;
    ++glass_frames;
    std::vector<uint8_t> depth, mask, depth_back, mask_back;
    std::string reason;
    compressor.compress(r.fused.data, static_cast<size_t>(r.fused.cols), static_cast<size_t>(r.fused.rows), r.fused.step,
                        r.fused.elemSize(), depth);
    encode_mask_rle(r.mask.data, r.mask.total(), mask);
    largest = std::max(largest, depth.size() + mask.size());
    ASSERT_TRUE(decompressor.decompress(depth.data(), depth.size(), 640, 480, 2, depth_back, reason)) << reason;
    ASSERT_TRUE(decode_mask_rle(mask.data(), mask.size(), 640 * 480, mask_back, reason)) << reason;
    EXPECT_EQ(depth_back, packed(r.fused));
    EXPECT_EQ(mask_back, packed(r.mask));
  }
  std::printf("[codec] largest compressed glass frame %zu B (raw %d B)\n", largest, 640 * 480 * 3);
  EXPECT_GE(glass_frames, 4u);
  EXPECT_LE(largest, 150u * 1024u);
}

}  // namespace
}  // namespace glassfuse::codec
