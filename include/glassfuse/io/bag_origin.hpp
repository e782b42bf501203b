#pragma once
// What an imported dataset keeps of the bag it came from (docs/dataset.md, `bag:` in dataset.yaml):
// each stream's topic name and header.frame_id, and the Range's radiation_type, so that `export`
// writes the recording back under the names the robot used (issue 28). Optional: a simulated
// dataset, or one imported by an older glassfuse, has none, and export then uses its defaults.
#include <cstdint>
#include <optional>
#include <string>

namespace YAML {
class Node;
class Emitter;
}  // namespace YAML

namespace glassfuse::io {

struct BagStream {
  std::string topic;     // as in the bag ("" = the dataset has no such stream from the bag)
  std::string frame_id;  // header.frame_id of its first message
  bool present() const { return !topic.empty(); }
};

struct BagOrigin {
  std::string file;  // the bag's file name (no folder), for the reader's information
  BagStream depth, camera_info, amplitude, range, pose;
  std::optional<uint8_t> radiation_type;  // sensor_msgs/Range: 0 ULTRASOUND, 1 INFRARED
  bool empty() const {
    return !depth.present() && !camera_info.present() && !amplitude.present() && !range.present() && !pose.present();
  }
};

// Longest topic or frame_id kept; longer (or with control characters) is refused on read.
constexpr size_t kMaxBagNameBytes = 256;

// Appends the `bag:` map to an emitter that is inside the top-level map.
void emit_bag_origin(YAML::Emitter& out, const BagOrigin& origin);

// Reads the `bag:` node of dataset.yaml; throws DatasetError naming `file` for a malformed one.
BagOrigin parse_bag_origin(const YAML::Node& node, const std::string& file);

}  // namespace glassfuse::io
