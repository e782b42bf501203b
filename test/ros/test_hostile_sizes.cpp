// Sizes a file states are bounded before anything is allocated (docs/ros.md, "Failure behaviour"):
// an MCAP or ROS 1 chunk's uncompressed size, a compressedDepth PNG's width x height, and one image
// cap for raw and compressed images equal to the dataset's. Each case was measured to allocate
// what the file claimed (1.1 GB from a 308 KB MCAP, 1.1 GB from a 600 KB bag, 1.83 GB for a PNG).
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "glassfuse/image_limits.hpp"
#include "glassfuse/ros/bag_import.hpp"
#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/mcap_writer.hpp"
#include "glassfuse/ros/messages.hpp"
#include "ros_test_data.hpp"

namespace glassfuse::ros {
namespace {

namespace fs = std::filesystem;

double peak_rss_mb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// Reads every message; the BagError's text ("" if none).
std::string read_all(const std::string& path) {
  try {
    auto bag = open_bag(path);
    bag->topics();
    BagMessage m;
    while (bag->next(m)) {
    }
  } catch (const BagError& e) {
    return e.what();
  }
  return "";
}

// An MCAP of one zstd chunk holding one small depth image; `stated` replaces the chunk's
// uncompressed size.
std::string mcap_with_chunk_size(const fs::path& dir, uint64_t stated) {
  const std::string file = (dir / ("chunk_" + std::to_string(stated) + ".mcap")).string();
  {
    McapWriter w(file, McapCompression::zstd);
    const uint16_t depth = w.add_ros2_channel("/d", "sensor_msgs/msg/Image");
    w.write(depth, 1, 1, encode_cdr(image_message(cv::Mat(48, 64, CV_16UC1, cv::Scalar(1000)), 1, "tof")));
    w.close();
  }
  std::vector<char> bytes = test::file_bytes(file);
  size_t at = 8;
  while (at + 9 <= bytes.size() && static_cast<uint8_t>(bytes[at]) != 0x06) {
    uint64_t length = 0;
    std::memcpy(&length, bytes.data() + at + 1, 8);
    at += 9 + length;
  }
  EXPECT_LT(at + 9 + 24, bytes.size()) << "no chunk record";
  std::memcpy(bytes.data() + at + 9 + 16, &stated, 8);  // after message start and end time
  std::ofstream(file, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return file;
}

TEST(HostileSizes, AnMcapChunkClaimingGigabytesIsRefusedNamingTheFile) {
  const auto dir = test::scratch_dir("mcap_chunk_sizes");
  const double before = peak_rss_mb();
  for (const uint64_t stated : {uint64_t{1} << 30, uint64_t{4} << 30, uint64_t{256} << 40}) {
    const std::string file = mcap_with_chunk_size(dir, stated);
    const std::string what = read_all(file);
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find("over the readers' cap of 80 MiB"), std::string::npos) << what;
  }
  // Under the cap but more than its few hundred zstd bytes can hold.
  const std::string over_ratio = read_all(mcap_with_chunk_size(dir, uint64_t{60} << 20));
  EXPECT_NE(over_ratio.find("zstd bytes can hold"), std::string::npos) << over_ratio;
  // Within both bounds, a lie is found while decompressing, with memory for what is really there.
  const std::string lie = read_all(mcap_with_chunk_size(dir, uint64_t{2} << 20));
  EXPECT_NE(lie.find("not its stated 2097152"), std::string::npos) << lie;
  EXPECT_LT(peak_rss_mb() - before, 64.0) << "a stated size was allocated";
}

// One ROS 1 record: <header length><name=value fields><data length><data>.
void put_record(std::string& out, const std::vector<std::pair<std::string, std::string>>& fields, const std::string& data) {
  std::string header;
  for (const auto& [name, value] : fields) {
    const std::string field = name + "=" + value;
    const uint32_t n = static_cast<uint32_t>(field.size());
    header.append(reinterpret_cast<const char*>(&n), 4).append(field);
  }
  const uint32_t h = static_cast<uint32_t>(header.size()), d = static_cast<uint32_t>(data.size());
  out.append(reinterpret_cast<const char*>(&h), 4).append(header).append(reinterpret_cast<const char*>(&d), 4).append(data);
}

template <class T>
std::string bytes_of(T v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof(T));
}

TEST(HostileSizes, ARos1ChunkJustUnderTheOldCapIsRefusedBeforeAllocating) {
  const auto dir = test::scratch_dir("ros1_chunk_size");
  const std::string file = (dir / "claims.bag").string();
  std::string bag = "#ROSBAG V2.0\n";
  put_record(bag, {{"op", bytes_of<uint8_t>(0x03)}, {"index_pos", bytes_of<uint64_t>(0)}, {"conn_count", bytes_of<uint32_t>(0)},
                   {"chunk_count", bytes_of<uint32_t>(1)}}, "");
  for (const char* codec : {"lz4", "bz2"}) {
    put_record(bag, {{"op", bytes_of<uint8_t>(0x05)}, {"compression", codec}, {"size", bytes_of<uint32_t>((1u << 30) - 4096)}},
               std::string(300000, 'x'));
  }
  std::ofstream(file, std::ios::binary).write(bag.data(), static_cast<std::streamsize>(bag.size()));
  const double before = peak_rss_mb();
  const std::string what = read_all(file);
  EXPECT_NE(what.find(file), std::string::npos) << what;
  EXPECT_NE(what.find("over the readers' cap of 80 MiB"), std::string::npos) << what;
  EXPECT_LT(peak_rss_mb() - before, 64.0) << "a stated size was allocated";
}

sensor_msgs::msg::CompressedImage compressed_depth(const std::vector<uint8_t>& png) {
  sensor_msgs::msg::CompressedImage m;
  m.format("16UC1; compressedDepth png");
  std::vector<uint8_t> data(12 + png.size(), 0);  // the 12-byte config header, then the PNG
  std::copy(png.begin(), png.end(), data.begin() + 12);
  m.data(data);
  return m;
}

// A PNG of 30000x30000 decoded for 13.5 s into 1.83 GB before any check: its header is read first.
TEST(HostileSizes, ACompressedDepthPngAboveTheImageCapIsRefusedFromItsHeader) {
  std::vector<uint8_t> png;
  ASSERT_TRUE(cv::imencode(".png", cv::Mat(8, 8, CV_16UC1, cv::Scalar(1200)), png));
  const auto set_be32 = [&](size_t at, uint32_t v) {
    for (int i = 0; i < 4; ++i) png[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (24 - 8 * i));
  };
  set_be32(16, 30000);  // IHDR width and height (its CRC is now wrong: the header must be read first)
  set_be32(20, 30000);
  try {
    compressed_depth_to_millimetres(compressed_depth(png));
    FAIL() << "decoded a 30000x30000 PNG";
  } catch (const MessageError& e) {
    EXPECT_NE(std::string(e.what()).find("30000x30000 is above the image cap"), std::string::npos) << e.what();
  }
  // 4097x4097 fits each side (8192) but not the pixel cap: refused alike.
  set_be32(16, 4097);
  set_be32(20, 4097);
  EXPECT_THROW(compressed_depth_to_millimetres(compressed_depth(png)), MessageError);
}

// The raw Image cap was 16384 a side, the dataset's 8192: import wrote datasets process refused.
TEST(HostileSizes, RawAndCompressedImagesShareTheDatasetsCap) {
  sensor_msgs::msg::Image image;
  image.encoding("16UC1");
  image.width(kMaxImageSide + 1);
  image.height(1);
  image.step(2 * (kMaxImageSide + 1));
  image.data(std::vector<uint8_t>(2 * (kMaxImageSide + 1), 0));
  DepthConversionStats stats;
  try {
    depth_to_millimetres(image, stats);
    FAIL() << "accepted an image wider than the dataset cap";
  } catch (const MessageError& e) {
    EXPECT_NE(std::string(e.what()).find("8193x1 is above the image cap"), std::string::npos) << e.what();
  }
  image.width(kMaxImageSide);
  image.step(2 * kMaxImageSide);
  image.data(std::vector<uint8_t>(2 * kMaxImageSide, 0));
  EXPECT_EQ(depth_to_millimetres(image, stats).cols, static_cast<int>(kMaxImageSide));
  EXPECT_NE(image_size_problem(kMaxImageSide, 4096), "");  // 32 Mpx: over the pixel cap
  EXPECT_EQ(image_size_problem(4096, 4096), "");
}

// Found by fuzz_mcap (test/fuzz/corpus/mcap/regression_empty_channel_record.mcap): a Channel
// record with an empty body, outside any chunk, escaped as "need 2 bytes of value at offset 0",
// naming no file.
TEST(HostileSizes, AShortRecordOutsideAChunkIsRefusedNamingTheFile) {
  const auto dir = test::scratch_dir("short_record");
  const std::string file = (dir / "short.mcap").string();
  std::string bytes("\x89MCAP0\r\n", 8);
  bytes += '\x04';
  bytes.append(8, '\0');  // a Channel record of 0 bytes
  bytes.append("\x89MCAP0\r\n", 8);
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  const std::string what = read_all(file);
  EXPECT_NE(what.find(file + ": corrupt record at byte 8"), std::string::npos) << what;
}

}  // namespace
}  // namespace glassfuse::ros
