#include "glassfuse/io/bag_origin.hpp"

#include <yaml-cpp/yaml.h>

#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/echoed.hpp"

namespace glassfuse::io {

namespace {

constexpr const char* kStreams[] = {"depth", "camera_info", "amplitude", "range", "pose"};

BagStream* stream_of(BagOrigin& o, const std::string& name) {
  if (name == "depth") return &o.depth;
  if (name == "camera_info") return &o.camera_info;
  if (name == "amplitude") return &o.amplitude;
  if (name == "range") return &o.range;
  if (name == "pose") return &o.pose;
  return nullptr;
}

std::string bag_name(const YAML::Node& map, const char* key, const std::string& where, bool required) {
  const YAML::Node value = map[key];
  if (!value) {
    if (required) throw DatasetError(where + ": missing '" + key + "'");
    return "";
  }
  if (!value.IsScalar()) throw DatasetError(where + ": '" + key + "' must be a string");
  const std::string text = value.Scalar();
  if (text.size() > kMaxBagNameBytes) {
    throw DatasetError(where + ": '" + key + "' is longer than " + std::to_string(kMaxBagNameBytes) + " bytes");
  }
  for (const char c : text) {
    if (static_cast<unsigned char>(c) < 0x20) throw DatasetError(where + ": '" + key + "' " + echoed(text) + " holds a control character");
  }
  return text;
}

}  // namespace

void emit_bag_origin(YAML::Emitter& out, const BagOrigin& origin) {
  out << YAML::Key << "bag" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "file" << YAML::Value << YAML::DoubleQuoted << origin.file;
  BagOrigin copy = origin;
  for (const char* name : kStreams) {
    const BagStream& s = *stream_of(copy, name);
    if (!s.present()) continue;
    out << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap;
    out << YAML::Key << "topic" << YAML::Value << YAML::DoubleQuoted << s.topic;
    out << YAML::Key << "frame_id" << YAML::Value << YAML::DoubleQuoted << s.frame_id;
    if (std::string(name) == "range" && origin.radiation_type) {
      out << YAML::Key << "radiation_type" << YAML::Value << static_cast<int>(*origin.radiation_type);
    }
    out << YAML::EndMap;
  }
  out << YAML::EndMap;
}

BagOrigin parse_bag_origin(const YAML::Node& node, const std::string& file) {
  const std::string where = file + ": bag";
  if (!node.IsMap()) throw DatasetError(where + " must be a map");
  BagOrigin o;
  o.file = bag_name(node, "file", where, false);
  for (const char* name : kStreams) {
    const YAML::Node s = node[name];
    if (!s) continue;
    const std::string here = where + "." + name;
    if (!s.IsMap()) throw DatasetError(here + " must be a map {topic, frame_id}");
    BagStream& out = *stream_of(o, name);
    out.topic = bag_name(s, "topic", here, true);
    if (out.topic.empty()) throw DatasetError(here + ": empty topic");
    out.frame_id = bag_name(s, "frame_id", here, false);
    if (std::string(name) == "range" && s["radiation_type"]) {
      int type = -1;
      try {
        type = s["radiation_type"].as<int>();
      } catch (const YAML::Exception&) {
      }
      if (type != 0 && type != 1) throw DatasetError(here + ": radiation_type must be 0 (ULTRASOUND) or 1 (INFRARED)");
      o.radiation_type = static_cast<uint8_t>(type);
    }
  }
  return o;
}

}  // namespace glassfuse::io
