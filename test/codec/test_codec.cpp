// The radio link's codecs: bit-exact round trips, refusals of corrupt input, and the size of a
// compressed glass frame as the node would send it (simulated head-on pane, preset 1).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include <zstd.h>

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

constexpr DepthFormat kFormats[] = {DepthFormat::kZigzagDeltaPlanes, DepthFormat::kDeltaPlanes};

TEST(DepthCodec, RoundTripsRandomWordsOfEverySizeBitForBitInBothFormats) {
  std::mt19937 rng(3);
  for (DepthFormat format : kFormats) {
    for (size_t bpp : {1u, 2u, 4u}) {
      const size_t w = 37, h = 23;
      std::vector<uint8_t> image(w * h * bpp);
      for (auto& b : image) b = static_cast<uint8_t>(rng());
      DepthCompressor compressor(1, format);
      DepthDecompressor decompressor;
      std::vector<uint8_t> compressed, back;
      std::string reason;
      compressor.compress(image.data(), w, h, w * bpp, bpp, compressed);
      ASSERT_TRUE(decompressor.decompress(compressed.data(), compressed.size(), w, h, bpp, back, reason, format)) << reason;
      EXPECT_EQ(back, image) << bpp << " B per pixel, " << depth_format_name(format);
    }
  }
}

// The documented wire format, rebuilt here from docs/qos.md's description rather than from the
// codec: zstd of the byte planes of (zigzag-mapped) left-neighbour residuals, the first pixel of a
// row predicted from the one above. Extreme words (0, 1, 0x7fff, 0x8000, 0xffff) wrap modulo 2^16.
TEST(DepthCodec, BothFormatsAreTheDocumentedPlanesOfTheResiduals) {
  const size_t w = 5, h = 3, n = w * h;
  const std::vector<uint16_t> image = {0,      1,    0xffff, 0x8000, 0x7fff,  // first row from 0
                                       1000,   998,  1003,   1003,   0,       //
                                       0x8000, 0,    0xffff, 2,      65000};
  for (DepthFormat format : kFormats) {
    std::vector<uint8_t> expected(2 * n);
    for (size_t i = 0; i < n; ++i) {
      const size_t x = i % w;
      const uint16_t prediction = x > 0 ? image[i - 1] : (i >= w ? image[i - w] : 0);
      const int residual = static_cast<int16_t>(static_cast<uint16_t>(image[i] - prediction));
      const uint16_t code = format == DepthFormat::kZigzagDeltaPlanes
                                ? static_cast<uint16_t>(residual >= 0 ? 2 * residual : -2 * residual - 1)
                                : static_cast<uint16_t>(residual);
      expected[i] = static_cast<uint8_t>(code & 0xff);
      expected[n + i] = static_cast<uint8_t>(code >> 8);
    }
    DepthCompressor compressor(1, format);
    std::vector<uint8_t> compressed;
    compressor.compress(reinterpret_cast<const uint8_t*>(image.data()), w, h, 2 * w, 2, compressed);
    std::vector<uint8_t> planes(2 * n);
    ASSERT_EQ(ZSTD_decompress(planes.data(), planes.size(), compressed.data(), compressed.size()), planes.size());
    EXPECT_EQ(planes, expected) << depth_format_name(format);
  }
  EXPECT_EQ(parse_depth_format("zstd-zigzag-delta-planes"), DepthFormat::kZigzagDeltaPlanes);
  EXPECT_EQ(parse_depth_format("zstd-delta-planes"), DepthFormat::kDeltaPlanes);
  EXPECT_FALSE(parse_depth_format("png"));
}

// The older format's bytes are not the newer one's: a decoder told the wrong format gets a
// different image, which is why the message names its format.
TEST(DepthCodec, TheFormatsDifferOnNegativeResiduals) {
  const std::vector<uint16_t> image = {500, 499, 497, 500, 490, 491};
  std::vector<uint8_t> zigzag, plain, back;
  DepthCompressor(1, DepthFormat::kZigzagDeltaPlanes).compress(reinterpret_cast<const uint8_t*>(image.data()), 6, 1, 12, 2, zigzag);
  DepthCompressor(1, DepthFormat::kDeltaPlanes).compress(reinterpret_cast<const uint8_t*>(image.data()), 6, 1, 12, 2, plain);
  DepthDecompressor decompressor;
  std::string reason;
  ASSERT_TRUE(decompressor.decompress(zigzag.data(), zigzag.size(), 6, 1, 2, back, reason, DepthFormat::kDeltaPlanes));
  EXPECT_NE(back, std::vector<uint8_t>(reinterpret_cast<const uint8_t*>(image.data()), reinterpret_cast<const uint8_t*>(image.data()) + 12));
  ASSERT_TRUE(decompressor.decompress(plain.data(), plain.size(), 6, 1, 2, back, reason, DepthFormat::kDeltaPlanes));
  EXPECT_EQ(back, std::vector<uint8_t>(reinterpret_cast<const uint8_t*>(image.data()), reinterpret_cast<const uint8_t*>(image.data()) + 12));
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

// The encoder skips 8 pixels at a time; runs that start and end at every offset around those
// words, and non-binary values inside a word of glass, must code as one pixel at a time would.
TEST(MaskCodec, RunsAtEveryOffsetCodeAsTheirLengths) {
  for (size_t pixels : {0u, 1u, 7u, 8u, 9u, 17u, 64u, 67u}) {
    for (size_t start = 0; start <= pixels; ++start) {
      for (size_t end = start; end <= pixels; end += 3) {
        std::vector<uint8_t> mask(pixels, 0);
        for (size_t i = start; i < end; ++i) mask[i] = 255;
        if (end - start > 9) mask[start + 9] = 40;  // non-binary inside a run of glass
        // The runs, one varint each (all < 128 here); without glass one run of zeros.
        std::vector<uint8_t> expected = {static_cast<uint8_t>(end > start ? start : pixels)};
        if (end > start) {
          expected.push_back(static_cast<uint8_t>(end - start));
          if (end < pixels) expected.push_back(static_cast<uint8_t>(pixels - end));
        }
        std::vector<uint8_t> coded;
        EXPECT_EQ(encode_mask_rle(mask.data(), mask.size(), coded), end - start > 9 ? 1u : 0u);
        EXPECT_EQ(coded, expected) << pixels << " px, glass " << start << ".." << end;
      }
    }
  }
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
  DepthCompressor compressor, plain_compressor(1, DepthFormat::kDeltaPlanes);
  DepthDecompressor decompressor;
  size_t glass_frames = 0, largest = 0, zigzag_total = 0, plain_total = 0;
  for (int i = 20; i < 28; ++i) {
    const sim::SimulatedFrame f = simulator.render(i);
    SonarReading reading;
    for (const auto& s : sonar) {
      if (s.stamp_ns <= f.stamp_ns) reading.range_m = s.range_m;
    }
    reading.stamp_ns = f.stamp_ns;
    const PipelineResult& r = pipeline.process({f.depth_mm, cv::Mat(), simulator.intrinsics(), f.stamp_ns}, reading);
    if (r.detections.empty()) continue;
    ++glass_frames;
    std::vector<uint8_t> depth, mask, depth_back, mask_back;
    std::string reason;
    compressor.compress(r.fused.data, static_cast<size_t>(r.fused.cols), static_cast<size_t>(r.fused.rows), r.fused.step,
                        r.fused.elemSize(), depth);
    encode_mask_rle(r.mask.data, r.mask.total(), mask);
    largest = std::max(largest, depth.size() + mask.size());
    std::vector<uint8_t> plain;
    plain_compressor.compress(r.fused.data, static_cast<size_t>(r.fused.cols), static_cast<size_t>(r.fused.rows),
                              r.fused.step, r.fused.elemSize(), plain);
    zigzag_total += depth.size();
    plain_total += plain.size();
    ASSERT_TRUE(decompressor.decompress(depth.data(), depth.size(), 640, 480, 2, depth_back, reason)) << reason;
    ASSERT_TRUE(decode_mask_rle(mask.data(), mask.size(), 640 * 480, mask_back, reason)) << reason;
    EXPECT_EQ(depth_back, packed(r.fused));
    EXPECT_EQ(mask_back, packed(r.mask));
  }
  std::printf("[codec] largest compressed glass frame %zu B (raw %d B); depth zigzag %zu B, plain %zu B\n", largest,
              640 * 480 * 3, zigzag_total, plain_total);
  EXPECT_GE(glass_frames, 4u);
  EXPECT_LE(largest, 150u * 1024u);
  // The sensor noise's small residuals of both signs: measured 20 % smaller with the zigzag map.
  EXPECT_LT(static_cast<double>(zigzag_total), 0.9 * static_cast<double>(plain_total));
}

}  // namespace
}  // namespace glassfuse::codec
