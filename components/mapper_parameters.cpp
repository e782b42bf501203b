#include "glassfuse/components/mapper_parameters.hpp"

#include <functional>

#include "glassfuse/errors.hpp"

namespace glassfuse {

namespace {

using M = MapperParameters;

struct MapperEntry {
  ParameterDescriptor descriptor;
  std::function<ParameterValue(const M&)> get;
  std::function<void(M&, const ParameterValue&)> set;
};

// One entry per field: `Stored` is the field's type, `Value` the ParameterValue alternative.
template <class Value, class Stored>
MapperEntry field(ParameterDescriptor descriptor, Stored& (*member)(M&)) {
  MapperEntry e;
  e.descriptor = std::move(descriptor);
  // The accessor is written once for both: reading through it never writes.
  e.get = [member](const M& m) -> ParameterValue { return static_cast<Value>(member(const_cast<M&>(m))); };
  e.set = [member](M& m, const ParameterValue& v) { member(m) = static_cast<Stored>(std::get<Value>(v)); };
  return e;
}

ParameterDescriptor number(const char* name, const char* description, bool read_only, double min, double max,
                           ParameterType type = ParameterType::kDouble) {
  return {name, type, description, read_only, true, min, max, type == ParameterType::kInteger ? 1.0 : 0.0, {}};
}

ParameterDescriptor text(const char* name, const std::string& description, bool read_only) {
  return {name, ParameterType::kString, description, read_only, false, 0, 0, 0, {}};
}

MapperEntry topic(const char* name, std::string& (*member)(M&), const std::string& what) {
  return field<std::string>(text(name, "DDS topic of " + what + " (prefixed by the node namespace)", true), member);
}

const std::vector<MapperEntry>& mapper_table() {
  static const std::vector<MapperEntry> table = [] {
    std::vector<MapperEntry> t;
    t.push_back(field<double>(number("mapper.resolution_m", "Octree leaf size, m. Fixed at start", true, 0.005, 1.0),
                              +[](M& m) -> double& { return m.occupancy.resolution_m; }));
    t.push_back(field<double>(number("mapper.max_range_m",
                                     "ToF range, m: farther returns and pixels without one free space up to it. "
                                     "Fixed at start",
                                     true, 0.1, 100.0),
                              +[](M& m) -> double& { return m.occupancy.max_range_m; }));
    t.push_back(field<int64_t>(number("mapper.stride",
                                      "Integrate every stride-th pixel in x and y (6: 107 x 80 rays per VGA frame). "
                                      "Fixed at start",
                                      true, 1, 64, ParameterType::kInteger),
                               +[](M& m) -> int& { return m.occupancy.stride; }));
    t.push_back(field<int64_t>(number("mapper.no_return_stride",
                                      "Of pixels without a return, free the ray of every n-th only (a multiple of "
                                      "mapper.stride; docs/mapping.md). Fixed at start",
                                      true, 1, 256, ParameterType::kInteger),
                               +[](M& m) -> int& { return m.occupancy.no_return_stride; }));
    t.push_back(field<double>(number("mapper.publish_period_s",
                                     "Seconds between two OctomapBinary publications (only when the map changed)",
                                     false, 0.05, 3600.0),
                              +[](M& m) -> double& { return m.publish_period_s; }));
    t.push_back(field<double>(number("mapper.max_pose_age_s",
                                     "Largest gap between a frame's stamp and the poses used for it, s; frames "
                                     "without such a pose are skipped (no_pose)",
                                     false, 0.0, 10.0),
                              +[](M& m) -> double& { return m.max_pose_age_s; }));
    t.push_back(field<bool>({"mapper.save", ParameterType::kBool,
                             "Trigger: true writes the octree to mapper.save_path (.bt), then reads false again",
                             false, false, 0, 0, 0, {}},
                            +[](M& m) -> bool& { return m.save; }));
    // Read-only: a path set remotely would let any caller write (replace) a file of its choosing.
    t.push_back(field<std::string>(text("mapper.save_path",
                                        "The .bt file mapper.save and the exit write (--save). Fixed at start", true),
                                   +[](M& m) -> std::string& { return m.save_path; }));
    t.push_back(field<std::string>(text("mapper.frame_id", "The poses' world frame, in the OctomapBinary header", false),
                                   +[](M& m) -> std::string& { return m.frame_id; }));
    t.push_back(field<double>(number("camera.fx", "Focal length x of the depth camera, px", false, 1, 1e5),
                              +[](M& m) -> double& { return m.camera.fx; }));
    t.push_back(field<double>(number("camera.fy", "Focal length y of the depth camera, px", false, 1, 1e5),
                              +[](M& m) -> double& { return m.camera.fy; }));
    t.push_back(field<double>(number("camera.cx", "Principal point x of the depth camera, px", false, -1e5, 1e5),
                              +[](M& m) -> double& { return m.camera.cx; }));
    t.push_back(field<double>(number("camera.cy", "Principal point y of the depth camera, px", false, -1e5, 1e5),
                              +[](M& m) -> double& { return m.camera.cy; }));
    t.push_back(topic("topics.fused", +[](M& m) -> std::string& { return m.fused_topic; }, "the FusedDepth input"));
    t.push_back(topic("topics.pose", +[](M& m) -> std::string& { return m.pose_topic; }, "the PoseStamped input"));
    t.push_back(topic("topics.octomap", +[](M& m) -> std::string& { return m.octomap_topic; },
                      "the OctomapBinary output"));
    t.push_back(topic("topics.diagnostics", +[](M& m) -> std::string& { return m.diagnostics_topic; },
                      "the Diagnostics output"));
    t.push_back(topic("topics.parameter_request", +[](M& m) -> std::string& { return m.parameter_request_topic; },
                      "parameter requests"));
    t.push_back(topic("topics.parameter_reply", +[](M& m) -> std::string& { return m.parameter_reply_topic; },
                      "parameter replies"));
    t.push_back(topic("topics.parameter_events", +[](M& m) -> std::string& { return m.parameter_events_topic; },
                      "parameter change events"));
    t.push_back(field<double>(number("diagnostics.period_s", "Seconds between two Diagnostics messages", false, 0.1, 60.0),
                              +[](M& m) -> double& { return m.diagnostics_period_s; }));
    return t;
  }();
  return table;
}

const MapperEntry& entry(const std::string& name) {
  for (const auto& e : mapper_table()) {
    if (e.descriptor.name == name) return e;
  }
  throw ParameterError(name, "no such parameter of the mapper");
}

}  // namespace

const std::vector<ParameterDescriptor>& mapper_parameter_descriptors() {
  static const std::vector<ParameterDescriptor> all = [] {
    std::vector<ParameterDescriptor> d;
    for (const auto& e : mapper_table()) d.push_back(e.descriptor);
    return d;
  }();
  return all;
}

ParameterValue get_mapper_parameter(const MapperParameters& params, const std::string& name) {
  return entry(name).get(params);
}

MapperParameters apply_mapper_parameters(const MapperParameters& base, const std::vector<ParameterAssignment>& batch,
                                         ReadOnly read_only) {
  MapperParameters out = base;
  for (const auto& a : batch) {
    const MapperEntry& e = entry(a.name);
    if (e.descriptor.read_only && read_only == ReadOnly::kRefuse) {
      throw ParameterError(a.name, "is read-only (set it in the parameter file or at start)");
    }
    const ParameterValue value = check_value(e.descriptor, a.value);
    if (a.name.rfind("topics.", 0) == 0 && std::get<std::string>(value).empty()) {
      throw ParameterError(a.name, "a topic name cannot be empty");
    }
    e.set(out, value);
  }
  const std::string error = occupancy::validate(out.occupancy);
  if (!error.empty()) throw ParameterError("mapper", error);
  if (out.save && out.save_path.empty()) throw ParameterError("mapper.save", "needs mapper.save_path (or --save FILE.bt)");
  return out;
}

std::vector<std::string> changed_mapper_parameters(const MapperParameters& before, const MapperParameters& after) {
  std::vector<std::string> names;
  for (const auto& e : mapper_table()) {
    if (e.get(before) != e.get(after)) names.push_back(e.descriptor.name);
  }
  return names;
}

}  // namespace glassfuse
