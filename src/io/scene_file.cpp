#include "glassfuse/io/scene_file.hpp"

#include <cmath>
#include <sstream>

#include "glassfuse/io/atomic_file.hpp"
#include "glassfuse/io/dataset.hpp"
#include "glassfuse/io/yaml_limits.hpp"

namespace glassfuse::io {

namespace {

const char* material_name(sim::Material m) {
  switch (m) {
    case sim::Material::kGlass: return "glass";
    case sim::Material::kMirror: return "mirror";
    case sim::Material::kOpaque: break;
  }
  return "opaque";
}

void put(std::ostringstream& out, const Eigen::Vector3d& v) { out << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']'; }

}  // namespace

void write_scene(const std::string& path, const std::vector<sim::SceneObject>& objects) {
  std::ostringstream out;
  out.precision(9);
  out << "format: glassfuse-scene\nversion: 1\nframe_id: world\nobjects:\n";
  for (const auto& o : objects) {
    out << "  - {name: \"" << o.name << "\", kind: " << (o.kind == sim::SceneObject::Kind::kBox ? "box" : "rectangle")
        << ", material: " << material_name(o.material) << ", centre: ";
    put(out, o.centre);
    out << ", size: ";
    put(out, o.size);
    out << ", yaw_deg: " << o.yaw_deg << ", pitch_deg: " << o.pitch_deg << "}\n";
  }
  try {
    write_file_atomically(path, out.str());
  } catch (const std::runtime_error& e) {
    throw DatasetError(e.what());
  }
}

std::vector<sim::SceneObject> read_scene(const std::string& path) {
  auto fail = [&](const YAML::Node& node, const std::string& what) -> DatasetError {
    return DatasetError(path + ":" + std::to_string(node.Mark().line + 1) + ": " + what);
  };
  YAML::Node root;
  try {
    root = load_yaml_file(path);
  } catch (const std::exception& e) {
    throw DatasetError(path + ": " + e.what());
  }
  if (!root.IsMap() || root["format"].as<std::string>("") != "glassfuse-scene" || root["version"].as<int>(0) != 1) {
    throw DatasetError(path + ": not a glassfuse-scene version 1 file");
  }
  const YAML::Node list = root["objects"];
  if (!list || !list.IsSequence()) throw fail(root, "missing list 'objects'");
  std::vector<sim::SceneObject> objects;
  for (const auto& o : list) {
    if (!o.IsMap()) throw fail(o, "an object must be a map");
    sim::SceneObject object;
    try {
      object.name = o["name"].as<std::string>("");
      const std::string kind = o["kind"].as<std::string>("");
      const std::string material = o["material"].as<std::string>("");
      if (kind == "box") {
        object.kind = sim::SceneObject::Kind::kBox;
      } else if (kind != "rectangle") {
        throw fail(o, "kind must be rectangle or box, not '" + kind + "'");
      }
      if (material == "glass") object.material = sim::Material::kGlass;
      else if (material == "mirror") object.material = sim::Material::kMirror;
      else if (material != "opaque") throw fail(o, "material must be opaque, glass or mirror, not '" + material + "'");
      const auto c = o["centre"].as<std::vector<double>>();
      const auto s = o["size"].as<std::vector<double>>();
      if (c.size() != 3 || s.size() != 3) throw fail(o, "centre and size must be [x, y, z]");
      object.centre = Eigen::Vector3d(c[0], c[1], c[2]);
      object.size = Eigen::Vector3d(s[0], s[1], s[2]);
      object.yaw_deg = o["yaw_deg"].as<double>(0.0);
      object.pitch_deg = o["pitch_deg"].as<double>(0.0);
    } catch (const YAML::Exception& e) {
      throw fail(o, std::string("bad object: ") + e.what());
    }
    const bool finite = object.centre.allFinite() && object.size.allFinite() && std::isfinite(object.yaw_deg) &&
                        std::isfinite(object.pitch_deg);
    if (!finite || (object.size.array() < 0).any()) throw fail(o, "centre, size and angles must be finite, sizes >= 0");
    objects.push_back(object);
  }
  return objects;
}

}  // namespace glassfuse::io
