#include "glassfuse/io/scenario_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <filesystem>
#include <fstream>
#include <set>

#include "glassfuse/io/yaml_limits.hpp"
#include "glassfuse/sim/geometry.hpp"

namespace glassfuse::io {

namespace {

class Reader {
 public:
  explicit Reader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& message) const {
    throw ScenarioError(path_ + ":" + std::to_string(node.Mark().line + 1) + ": " + message);
  }
  void keys(const YAML::Node& map, const std::set<std::string>& allowed, const std::string& where) const {
    if (!map.IsMap()) fail(map, where + " must be a map");
    for (const auto& item : map) {
      const auto key = item.first.as<std::string>();
      if (allowed.count(key) == 0) {
        std::string known;
        for (const auto& k : allowed) known += (known.empty() ? "" : ", ") + k;
        fail(item.first, "unknown key '" + key + "' in " + where + " (known: " + known + ")");
      }
    }
  }
  template <class T>
  void get(const YAML::Node& map, const std::string& key, T& out) const {
    const YAML::Node value = map[key];
    if (!value) return;
    try {
      out = value.as<T>();
    } catch (const YAML::Exception&) {
      fail(value, "'" + key + "' has a bad value");
    }
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(out)) fail(value, "'" + key + "' must be a finite number (not .nan or .inf)");
    }
  }
  // A map of plain numbers: its keys must be among `fields`, and each present one is read.
  template <class T>
  void section(const YAML::Node& map, const std::string& where,
               std::initializer_list<std::pair<const char*, T*>> fields) const {
    std::set<std::string> allowed;
    for (const auto& [key, out] : fields) allowed.insert(key);
    keys(map, allowed, where);
    for (const auto& [key, out] : fields) get(map, key, *out);
  }
  // A required vector under `key` of `map`: a missing one is named with the map's line (an absent
  // key is an invalid node in yaml-cpp, whose Mark() and Type() throw; found by fuzzing).
  Eigen::Vector3d vec3(const YAML::Node& map, const std::string& key) const {
    const YAML::Node node = required(map, key);
    if (!node.IsSequence() || node.size() != 3) fail(node, "'" + key + "' must be [x, y, z]");
    return {element(node[0], key), element(node[1], key), element(node[2], key)};
  }
  Eigen::Vector2d vec2(const YAML::Node& map, const std::string& key) const {
    const YAML::Node node = required(map, key);
    if (!node.IsSequence() || node.size() != 2) fail(node, "'" + key + "' must be [a, b]");
    return {element(node[0], key), element(node[1], key)};
  }
  YAML::Node required(const YAML::Node& map, const std::string& key) const {
    const YAML::Node node = map[key];
    if (!node) fail(map, "missing '" + key + "'");
    return node;
  }
  // One number of a vector; anything else (found by fuzzing: `[0, 0*9, 4]`) is refused with its line.
  double element(const YAML::Node& node, const std::string& key) const {
    double v = 0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, "'" + key + "' must hold numbers");
    }
    // simulate accepted a NaN object centre and wrote a scene.yaml that map then refused.
    if (!std::isfinite(v)) fail(node, "'" + key + "' must hold finite numbers (not .nan or .inf)");
    return v;
  }

 private:
  std::string path_;
};

// Whether a rectangle of `size` centred at `offset` lies inside one of `outline` centred at 0.
bool lies_inside(const Eigen::Vector2d& offset, const Eigen::Vector2d& size, const Eigen::Vector2d& outline) {
  return ((offset.cwiseAbs() + size / 2).array() <= outline.array() / 2 + 1e-9).all();
}

// A glass pane with an opaque frame of `width` around it, in the pane's plane.
void add_frame(const sim::SceneObject& pane, double width, std::vector<sim::SceneObject>& out) {
  const Eigen::Matrix3d axes = sim::rotation(pane.yaw_deg, pane.pitch_deg);
  const double w = pane.size.x(), h = pane.size.y();
  const struct {
    double dx, dy, sx, sy;
  } bars[4] = {{0, -(h + width) / 2, w + 2 * width, width},
               {0, (h + width) / 2, w + 2 * width, width},
               {-(w + width) / 2, 0, width, h},
               {(w + width) / 2, 0, width, h}};
  for (const auto& b : bars) {
    sim::SceneObject bar;
    bar.kind = sim::SceneObject::Kind::kRectangle;
    bar.material = sim::Material::kOpaque;
    bar.centre = pane.centre + b.dx * axes.col(0) + b.dy * axes.col(1);
    bar.size = Eigen::Vector3d(b.sx, b.sy, 0);
    bar.yaw_deg = pane.yaw_deg;
    bar.pitch_deg = pane.pitch_deg;
    bar.name = pane.name + "/frame";
    out.push_back(bar);
  }
}

// An opaque wall with framed glass panes set into it: the opaque parts around each opening are
// generated as strips (left of, right of, above and below the openings).
struct Opening {
  Eigen::Vector2d offset;  // opening centre in wall-local (right, down) coordinates
  Eigen::Vector2d size;
  double frame = 0.05;
  bool glass = true;  // false: the frame around an open hole (a pane taken out, a door left open)
  std::vector<sim::Sticker> stickers;
};

void add_wall(const sim::SceneObject& wall, std::vector<Opening> openings, std::vector<sim::SceneObject>& out) {
  const Eigen::Matrix3d axes = sim::rotation(wall.yaw_deg, wall.pitch_deg);
  const double w = wall.size.x(), h = wall.size.y();
  auto piece = [&](double x0, double x1, double y0, double y1, sim::Material material, const std::string& suffix) {
    if (x1 - x0 <= 1e-6 || y1 - y0 <= 1e-6) return;
    sim::SceneObject o = wall;
    o.material = material;
    o.centre = wall.centre + 0.5 * (x0 + x1) * axes.col(0) + 0.5 * (y0 + y1) * axes.col(1);
    o.size = Eigen::Vector3d(x1 - x0, y1 - y0, 0);
    o.name = wall.name + suffix;
    o.stickers.clear();
    out.push_back(o);
  };
  std::sort(openings.begin(), openings.end(), [](const Opening& a, const Opening& b) { return a.offset.x() < b.offset.x(); });
  double x = -w / 2;
  for (const Opening& o : openings) {
    const double x0 = o.offset.x() - o.size.x() / 2, x1 = o.offset.x() + o.size.x() / 2;
    const double y0 = o.offset.y() - o.size.y() / 2, y1 = o.offset.y() + o.size.y() / 2;
    piece(x, x0, -h / 2, h / 2, sim::Material::kOpaque, "/strip");
    piece(x0, x1, -h / 2, y0, sim::Material::kOpaque, "/above");
    piece(x0, x1, y1, h / 2, sim::Material::kOpaque, "/below");
    sim::SceneObject pane = wall;
    pane.material = sim::Material::kGlass;
    pane.centre = wall.centre + o.offset.x() * axes.col(0) + o.offset.y() * axes.col(1);
    pane.size = Eigen::Vector3d(o.size.x() - 2 * o.frame, o.size.y() - 2 * o.frame, 0);
    pane.stickers = o.stickers;
    pane.name = wall.name + "/pane";
    if (o.glass) out.push_back(pane);
    if (o.frame > 0) add_frame(pane, o.frame, out);
    x = x1;
  }
  piece(x, w / 2, -h / 2, h / 2, sim::Material::kOpaque, "/strip");
}

// The physical sensor model (docs/simulator.md, "The physical sensor model"); a number outside its
// physical range is refused with its line, as everywhere in a scenario.
void read_sensor(const Reader& r, const YAML::Node& k, sim::ToFSensorModel& m) {
  r.keys(k, {"model", "white_saturation_range_m", "diffuse_albedo", "min_amplitude", "ambient", "saturation",
             "depth_noise_ref_m", "ambiguity_range_m", "relative_illumination_exponent", "glass_transmittance",
             "psf_core_sigma_px", "scatter_fraction", "scatter_core_px", "scatter_exponent", "illuminator_aperture_m",
             "specular_lobe_deg", "multipath_strength", "multipath_cell_px", "double_glazing_gap_m"},
         "sensor");
  // Absent, the model stays what it was (a suite row's override keeps its scenario's model).
  std::string model = m.kind == sim::SensorModelKind::kPhysical ? "physical" : "radius_law";
  r.get(k, "model", model);
  if (model == "physical") m.kind = sim::SensorModelKind::kPhysical;
  else if (model == "radius_law") m.kind = sim::SensorModelKind::kRadiusLaw;
  else r.fail(k["model"], "sensor.model must be physical or radius_law, not '" + model.substr(0, 200) + "'");
  const std::initializer_list<std::pair<const char*, double*>> numbers = {
      {"white_saturation_range_m", &m.white_saturation_range_m}, {"diffuse_albedo", &m.diffuse_albedo},
      {"min_amplitude", &m.min_amplitude}, {"ambient", &m.ambient}, {"depth_noise_ref_m", &m.depth_noise_ref_m},
      {"ambiguity_range_m", &m.ambiguity_range_m}, {"relative_illumination_exponent", &m.relative_illumination_exponent},
      {"glass_transmittance", &m.glass_transmittance}, {"psf_core_sigma_px", &m.psf_core_sigma_px},
      {"scatter_fraction", &m.scatter_fraction}, {"scatter_core_px", &m.scatter_core_px},
      {"scatter_exponent", &m.scatter_exponent}, {"illuminator_aperture_m", &m.illuminator_aperture_m},
      {"specular_lobe_deg", &m.specular_lobe_deg}, {"multipath_strength", &m.multipath_strength},
      {"double_glazing_gap_m", &m.double_glazing_gap_m}};
  for (const auto& [key, out] : numbers) {
    r.get(k, key, *out);
    if (!std::isfinite(*out)) r.fail(k[key], std::string("sensor.") + key + " must be a finite number");
  }
  r.get(k, "saturation", m.saturation);
  r.get(k, "multipath_cell_px", m.multipath_cell_px);
  auto require = [&](const char* key, bool ok, const char* rule) {
    if (!ok) r.fail(k[key] ? k[key] : k, std::string("sensor.") + key + " must be " + rule);
  };
  require("white_saturation_range_m", m.white_saturation_range_m > 0 && m.white_saturation_range_m <= 10, "in (0, 10]");
  require("diffuse_albedo", m.diffuse_albedo >= 0 && m.diffuse_albedo <= 1, "in [0, 1]");
  require("min_amplitude", m.min_amplitude > 0 && m.min_amplitude < 1, "in (0, 1)");
  require("ambient", m.ambient >= 0 && m.ambient < 1, "in [0, 1)");
  require("depth_noise_ref_m", m.depth_noise_ref_m >= 0 && m.depth_noise_ref_m <= 1, "in [0, 1]");
  require("ambiguity_range_m", m.ambiguity_range_m >= 1 && m.ambiguity_range_m <= 100, "in [1, 100]");
  require("relative_illumination_exponent", m.relative_illumination_exponent >= 0 && m.relative_illumination_exponent <= 8,
          "in [0, 8]");
  require("glass_transmittance", m.glass_transmittance > 0 && m.glass_transmittance <= 1, "in (0, 1]");
  require("psf_core_sigma_px", m.psf_core_sigma_px >= 0 && m.psf_core_sigma_px <= 10, "in [0, 10]");
  require("scatter_fraction", m.scatter_fraction >= 0 && m.scatter_fraction <= 0.5, "in [0, 0.5]");
  require("scatter_core_px", m.scatter_core_px > 0 && m.scatter_core_px <= 100, "in (0, 100]");
  require("scatter_exponent", m.scatter_exponent > 2 && m.scatter_exponent <= 6, "in (2, 6]");
  require("illuminator_aperture_m", m.illuminator_aperture_m >= 0 && m.illuminator_aperture_m <= 0.1, "in [0, 0.1]");
  require("specular_lobe_deg", m.specular_lobe_deg >= 0 && m.specular_lobe_deg <= 10, "in [0, 10]");
  require("multipath_strength", m.multipath_strength >= 0 && m.multipath_strength <= 10, "in [0, 10]");
  require("multipath_cell_px", m.multipath_cell_px >= 4 && m.multipath_cell_px <= 64, "in [4, 64]");
  require("double_glazing_gap_m", m.double_glazing_gap_m >= 0 && m.double_glazing_gap_m <= 0.2, "in [0, 0.2]");
}

sim::Scenario read_scenario(const std::string& path, const YAML::Node& root) {
  const Reader r(path);
  r.keys(root, {"name", "description", "seed", "frames", "rate_hz", "camera", "tof", "speckle", "sensor", "sonar", "trajectory",
                "objects"},
         "the scenario");
  sim::Scenario s;
  r.get(root, "name", s.name);
  r.get(root, "description", s.description);
  r.get(root, "seed", s.seed);
  r.get(root, "frames", s.frames);
  r.get(root, "rate_hz", s.rate_hz);
  if (s.frames <= 0) r.fail(root["frames"], "frames must be > 0");
  if (!(s.rate_hz > 0)) r.fail(root["rate_hz"], "rate_hz must be > 0");
  if (const auto c = root["camera"]) {
    r.keys(c, {"width", "height", "hfov_deg", "vfov_deg"}, "camera");  // ints and doubles: no section()
    r.get(c, "width", s.camera.width);
    r.get(c, "height", s.camera.height);
    r.get(c, "hfov_deg", s.camera.hfov_deg);
    r.get(c, "vfov_deg", s.camera.vfov_deg);
  }
  if (const auto t = root["tof"]) {
    auto& m = s.tof;
    r.section<double>(t, "tof", {{"min_range_m", &m.min_range_m}, {"max_range_m", &m.max_range_m},
                                 {"noise_a_m", &m.noise_a_m}, {"noise_b_per_m", &m.noise_b_per_m},
                                 {"grazing_deg", &m.grazing_deg}, {"mixed_pixel_probability", &m.mixed_pixel_probability},
                                 {"mixed_edge_m", &m.mixed_edge_m}, {"glass_transmit_range_m", &m.glass_transmit_range_m},
                                 {"dropout_probability", &m.dropout_probability}});
  }
  if (const auto k = root["speckle"]) {
    auto& m = s.speckle;
    r.section<double>(k, "speckle", {{"radius_px_at_1m", &m.radius_px_at_1m}, {"exponent", &m.exponent},
                                     {"radius_jitter", &m.radius_jitter}, {"max_range_m", &m.max_range_m},
                                     {"core_range_m", &m.core_range_m}, {"core_fraction", &m.core_fraction},
                                     {"rim_irregularity", &m.rim_irregularity}, {"edge_snr", &m.edge_snr},
                                     {"amplitude_filter_px", &m.amplitude_filter_px},
                                     {"off_axis_exponent", &m.off_axis_exponent},
                                     {"illuminator_offset_m", &m.illuminator_offset_m},
                                     {"glass_reflectance", &m.glass_reflectance}});
    // The model's exponents, ratios and range must be physical: a bad value is a typo, not a choice.
    auto require = [&](const char* key, bool ok, const char* rule) {
      if (!ok) r.fail(k[key] ? k[key] : k, std::string("speckle.") + key + " must be " + rule);
    };
    require("radius_px_at_1m", m.radius_px_at_1m > 0, "> 0");
    require("exponent", m.exponent >= 0.1 && m.exponent <= 2.0, "in [0.1, 2]");
    require("radius_jitter", m.radius_jitter >= 0 && m.radius_jitter < 0.5, "in [0, 0.5)");
    require("max_range_m", m.max_range_m > 0, "> 0");
    require("core_range_m", m.core_range_m >= 0, ">= 0");
    require("core_fraction", m.core_fraction >= 0 && m.core_fraction < 1, "in [0, 1)");
    require("rim_irregularity", m.rim_irregularity >= 0 && m.rim_irregularity <= 0.3, "in [0, 0.3]");
    require("edge_snr", m.edge_snr > 0, "> 0");
    require("amplitude_filter_px", m.amplitude_filter_px >= 1 && m.amplitude_filter_px <= 9, "in [1, 9]");
    require("off_axis_exponent", m.off_axis_exponent >= 0, ">= 0");
    require("glass_reflectance", m.glass_reflectance > 0 && m.glass_reflectance <= 1, "in (0, 1]");
  }
  if (const auto k = root["sensor"]) read_sensor(r, k, s.sensor);
  if (const auto n = root["sonar"]) {
    auto& m = s.sonar;
    r.section<double>(n, "sonar", {{"rate_hz", &m.rate_hz}, {"half_angle_deg", &m.half_angle_deg},
                                   {"echo_angle_deg", &m.echo_angle_deg}, {"noise_m", &m.noise_m}, {"step_m", &m.step_m},
                                   {"min_range_m", &m.min_range_m}, {"max_range_m", &m.max_range_m},
                                   {"field_of_view_rad", &m.field_of_view_rad}});
  }
  const auto trajectory = root["trajectory"];
  if (!trajectory) r.fail(root, "missing 'trajectory'");
  r.keys(trajectory, {"keyframes", "jitter", "odometry"}, "trajectory");
  if (const auto o = trajectory["odometry"]) {
    auto& m = s.odometry;
    r.section<double>(o, "odometry", {{"drift_fraction", &m.drift_fraction}, {"yaw_drift_deg_per_m", &m.yaw_drift_deg_per_m},
                                      {"noise_m", &m.noise_m}, {"noise_deg", &m.noise_deg}});
  }
  if (const auto j = trajectory["jitter"]) {
    r.section<double>(j, "jitter", {{"position_m", &s.jitter.position_m}, {"yaw_deg", &s.jitter.yaw_deg},
                                    {"pitch_deg", &s.jitter.pitch_deg}, {"roll_deg", &s.jitter.roll_deg}});
  }
  const auto keyframes = trajectory["keyframes"];
  if (!keyframes || !keyframes.IsSequence() || keyframes.size() == 0) r.fail(trajectory, "trajectory needs keyframes");
  for (const auto& k : keyframes) {
    r.keys(k, {"t", "position", "yaw_deg", "pitch_deg", "roll_deg"}, "a keyframe");
    sim::Keyframe key;
    r.get(k, "t", key.t_s);
    if (k["position"]) key.position = r.vec3(k, "position");
    r.get(k, "yaw_deg", key.yaw_deg);
    r.get(k, "pitch_deg", key.pitch_deg);
    r.get(k, "roll_deg", key.roll_deg);
    if (!s.keyframes.empty() && key.t_s < s.keyframes.back().t_s) r.fail(k, "keyframes must be in time order");
    s.keyframes.push_back(key);
  }
  const auto objects = root["objects"];
  if (!objects || !objects.IsSequence()) r.fail(root, "missing list 'objects'");
  for (const auto& o : objects) {
    r.keys(o, {"type", "name", "material", "centre", "size", "yaw_deg", "pitch_deg", "frame", "stickers", "openings",
               "reflectance"},
           "an object");
    sim::SceneObject object;
    std::string type = "rectangle", material = "opaque";
    r.get(o, "type", type);
    r.get(o, "name", object.name);
    r.get(o, "material", material);
    if (type == "pane") {
      object.material = sim::Material::kGlass;
      if (o["material"]) r.fail(o["material"], "a pane is glass; use a rectangle for other materials");
    } else if (type == "box") {
      object.kind = sim::SceneObject::Kind::kBox;
    } else if (type != "rectangle" && type != "wall") {
      r.fail(o["type"], "type must be pane, rectangle, wall or box, not '" + type + "'");
    }
    if (type != "pane") {
      if (material == "glass") object.material = sim::Material::kGlass;
      else if (material == "mirror") object.material = sim::Material::kMirror;
      else if (material != "opaque") r.fail(o["material"], "material must be glass, mirror or opaque");
    }
    if (o["reflectance"]) {
      if (object.material != sim::Material::kMirror) r.fail(o["reflectance"], "reflectance is for mirrors only");
      r.get(o, "reflectance", object.reflectance);
      if (!(object.reflectance > 0 && object.reflectance <= 1)) r.fail(o["reflectance"], "reflectance must be in (0, 1]");
    }
    if (!o["centre"] || !o["size"]) r.fail(o, "an object needs centre and size");
    object.centre = r.vec3(o, "centre");
    // Geometry the renderer would draw otherwise than written is refused, not silently redrawn.
    const auto positive = [&](const YAML::Node& node, const Eigen::Vector2d& size, const char* what) {
      if (!(size.x() > 0 && size.y() > 0)) r.fail(node, std::string(what) + " size must be > 0");
    };
    const bool box = object.kind == sim::SceneObject::Kind::kBox;
    if (box) {
      object.size = r.vec3(o, "size");
      if (!(object.size.minCoeff() > 0)) r.fail(o["size"], "a box's size must be > 0");
      for (const char* key : {"yaw_deg", "pitch_deg", "frame", "stickers"}) {
        if (o[key]) r.fail(o[key], std::string("a box is axis-aligned, without frame or stickers: no ") + key);
      }
    } else {
      const Eigen::Vector2d size = r.vec2(o, "size");
      positive(o["size"], size, "an object's");
      object.size = Eigen::Vector3d(size.x(), size.y(), 0);
    }
    r.get(o, "yaw_deg", object.yaw_deg);
    r.get(o, "pitch_deg", object.pitch_deg);
    // Stickers lie on the glass they are stuck to (pane-local, metres from its centre).
    auto read_stickers = [&](const YAML::Node& list, const Eigen::Vector2d& glass) {
      std::vector<sim::Sticker> out;
      for (const auto& st : list) {
        r.keys(st, {"centre", "size"}, "a sticker");
        sim::Sticker sticker;
        sticker.centre = r.vec2(st, "centre");
        sticker.size = r.vec2(st, "size");
        positive(st["size"], sticker.size, "a sticker's");
        if (!lies_inside(sticker.centre, sticker.size, glass)) {
          r.fail(st, "a sticker must lie on its pane");
        }
        out.push_back(sticker);
      }
      return out;
    };
    // An opening's frame lies inside its outline: it leaves glass only if narrower than half of it.
    const auto check_frame = [&](const YAML::Node& opening, double width, const Eigen::Vector2d& size) {
      const YAML::Node node = opening["frame"] ? opening["frame"] : opening;
      if (!(width >= 0)) r.fail(node, "frame must be >= 0");
      if (width > 0 && 2 * width >= size.minCoeff()) {
        r.fail(node, opening["frame"] ? "frame must be narrower than half the opening"
                                      : "the default frame (0.05 m) must be narrower than half the opening: set its frame");
      }
    };
    if (type == "wall") {
      if (o["stickers"]) r.fail(o["stickers"], "stickers go on a wall's openings, not on the wall");
      if (o["frame"]) r.fail(o["frame"], "a wall's frames are its openings': set frame in each opening");
      if (object.material != sim::Material::kOpaque) r.fail(o["material"], "a wall is opaque; its openings hold the glass");
      std::vector<Opening> openings;
      const Eigen::Vector2d wall = object.size.head<2>();
      for (const auto& op : o["openings"]) {
        r.keys(op, {"offset", "size", "frame", "glass", "stickers"}, "an opening");
        Opening opening;
        opening.offset = r.vec2(op, "offset");
        opening.size = r.vec2(op, "size");
        positive(op["size"], opening.size, "an opening's");
        if (!lies_inside(opening.offset, opening.size, wall)) {
          r.fail(op, "an opening must lie inside its wall");
        }
        // The wall is built as strips between openings in x: openings side by side, never stacked.
        for (const Opening& other : openings) {
          if (std::abs(opening.offset.x() - other.offset.x()) < (opening.size.x() + other.size.x()) / 2 - 1e-9) {
            r.fail(op, "openings of a wall must not overlap in x (stack panes as separate walls or panes)");
          }
        }
        r.get(op, "frame", opening.frame);
        check_frame(op, opening.frame, opening.size);
        r.get(op, "glass", opening.glass);
        if (const auto stickers = op["stickers"]) {
          if (!opening.glass) r.fail(stickers, "an opening without glass has nothing to stick stickers on");
          opening.stickers = read_stickers(stickers, opening.size - Eigen::Vector2d::Constant(2 * opening.frame));
        }
        openings.push_back(opening);
      }
      add_wall(object, openings, s.objects);
      continue;
    }
    if (o["openings"]) r.fail(o["openings"], "openings are for walls only");
    if (const auto stickers = o["stickers"]) {
      if (object.material != sim::Material::kGlass) r.fail(stickers, "stickers are for glass only");
      object.stickers = read_stickers(stickers, object.size.head<2>());
    }
    s.objects.push_back(object);
    double frame = 0;
    r.get(o, "frame", frame);
    if (!(frame >= 0)) r.fail(o["frame"], "frame must be >= 0");  // drawn around the object: any width
    if (frame > 0) add_frame(object, frame, s.objects);
  }
  return s;
}

}  // namespace

void read_sensor_model(const std::string& where, const YAML::Node& node, sim::ToFSensorModel& model) {
  read_sensor(Reader(where), node, model);
}

sim::Scenario load_scenario(const std::string& path) {
  if (!std::filesystem::is_regular_file(path)) throw ScenarioError(path + ": cannot open scenario file");
  YAML::Node root;
  try {
    root = load_yaml_file(path);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  // The reader names every shape it checks; a yaml-cpp exception that still escapes it (a node shape
  // no check foresaw) is the file's fault too, and is said as such rather than ending the program.
  try {
    return read_scenario(path, root);
  } catch (const YAML::Exception& e) {
    const std::string line = e.mark.is_null() ? "" : std::to_string(e.mark.line + 1) + ":";
    throw ScenarioError(path + ":" + line + " unreadable scenario: " + e.msg);
  }
}

}  // namespace glassfuse::io
