// libFuzzer: an MCAP file from outside bytes, read through open_bag as `import` reads it: records,
// chunks (none, zstd, lz4: their stated uncompressed size, the decompression, the records inside)
// and the messages, each Image or CompressedImage converted to millimetres. The seeds
// (corpus/mcap/, written by make_mcap_seeds.py) are small valid files of each compression; a
// refusal is fine, a crash, a hang or an allocation beyond -rss_limit_mb is a finding.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "glassfuse/ros/bag_reader.hpp"
#include "glassfuse/ros/conversion.hpp"
#include "glassfuse/ros/messages.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace glassfuse::ros;
  static const std::string path = (fs::temp_directory_path() / ("glassfuse_fuzz_mcap_" + std::to_string(::getpid()) + ".mcap")).string();
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    auto bag = open_bag(path);
    bag->topics();
    BagMessage m;
    for (int i = 0; i < 10000 && bag->next(m); ++i) {
      try {
        if (m.topic->type == "sensor_msgs/msg/Image") {
          sensor_msgs::msg::Image image;
          decode(m.data, m.topic->serialization, image);
          DepthConversionStats stats;
          depth_to_millimetres(image, stats);
        } else if (m.topic->type == "sensor_msgs/msg/CompressedImage") {
          sensor_msgs::msg::CompressedImage image;
          decode(m.data, m.topic->serialization, image);
          compressed_depth_to_millimetres(image);
        }
      } catch (const MessageError&) {
      }
    }
  } catch (const BagError&) {
  }
  return 0;
}
