#include "glassfuse/components/node_parameters.hpp"

#include <functional>
#include <tuple>

#include "glassfuse/errors.hpp"

namespace glassfuse {

namespace {

struct ComponentEntry {
  ParameterDescriptor descriptor;
  std::function<ParameterValue(const ComponentParameters&)> get;
  std::function<void(ComponentParameters&, const ParameterValue&)> set;
};

ComponentEntry topic(const std::string& name, std::string ComponentParameters::*member, const std::string& what) {
  ComponentEntry entry;
  entry.descriptor.name = name;
  entry.descriptor.type = ParameterType::kString;
  entry.descriptor.description = "DDS topic of " + what + " (prefixed by the node namespace)";
  entry.descriptor.read_only = true;  // readers and writers are made once, at start
  entry.get = [member](const ComponentParameters& c) -> ParameterValue { return c.*member; };
  entry.set = [member](ComponentParameters& c, const ParameterValue& v) { c.*member = std::get<std::string>(v); };
  return entry;
}

ComponentEntry integer(const std::string& name, int64_t ComponentParameters::*member, const std::string& description,
                       bool read_only, double min, double max) {
  ComponentEntry entry;
  entry.descriptor = {name, ParameterType::kInteger, description, read_only, true, min, max, 1, {}};
  entry.get = [member](const ComponentParameters& c) -> ParameterValue { return c.*member; };
  entry.set = [member](ComponentParameters& c, const ParameterValue& v) { c.*member = std::get<int64_t>(v); };
  return entry;
}

const std::vector<ComponentEntry>& component_table() {
  using C = ComponentParameters;
  static const std::vector<ComponentEntry> table = [] {
    std::vector<ComponentEntry> t;
    t.push_back(topic("topics.depth", &C::depth_topic, "the DepthFrame input"));
    t.push_back(topic("topics.range", &C::range_topic, "the sonar Range input"));
    t.push_back(topic("topics.fused", &C::fused_topic, "the FusedDepth output"));
    t.push_back(topic("topics.diagnostics", &C::diagnostics_topic, "the Diagnostics output"));
    t.push_back(topic("topics.parameter_request", &C::parameter_request_topic, "parameter requests"));
    t.push_back(topic("topics.parameter_reply", &C::parameter_reply_topic, "parameter replies"));
    t.push_back(topic("topics.parameter_events", &C::parameter_events_topic, "parameter change events"));
    t.push_back(topic("topics.pose", &C::pose_topic, "the PoseStamped odometry input"));
    t.push_back(topic("topics.map", &C::map_topic, "the GlassMap output"));
    t.push_back(topic("topics.fused_compressed", &C::compressed_topic, "the CompressedFusedDepth (radio link) output"));
    ComponentEntry period;
    period.descriptor = {"diagnostics.period_s", ParameterType::kDouble, "Seconds between two Diagnostics messages",
                         false, true, 0.1, 60.0, 0, {}};
    period.get = [](const C& c) -> ParameterValue { return c.diagnostics_period_s; };
    period.set = [](C& c, const ParameterValue& v) { c.diagnostics_period_s = std::get<double>(v); };
    t.push_back(period);
    for (auto [name, member, what] : {std::tuple{"input.max_width", &C::max_width, "width"},
                                      std::tuple{"input.max_height", &C::max_height, "height"}}) {
      ComponentEntry limit;
      limit.descriptor = {name, ParameterType::kInteger,
                          std::string("Largest DepthFrame ") + what + " accepted; larger frames are refused as too_large",
                          false, true, 1, 8192, 0, {}};
      limit.get = [member = member](const C& c) -> ParameterValue { return static_cast<int64_t>(c.*member); };
      limit.set = [member = member](C& c, const ParameterValue& v) { c.*member = static_cast<int>(std::get<int64_t>(v)); };
      t.push_back(limit);
    }
    t.push_back(integer("remote.every_nth", &C::remote_every_nth,
                        "Publish every n-th fused frame on the compressed (radio link) topic; 1 = every frame", false,
                        1, 100));
    t.push_back(integer("remote.max_bytes_per_s", &C::remote_max_bytes_per_s,
                        "Bandwidth cap of the compressed topic in bytes/s (Fast DDS flow controller, 100 ms periods); "
                        "0 = no cap. Fixed at start",
                        true, 0, 1e9));
    return t;
  }();
  return table;
}

const ComponentEntry* find_component_entry(const std::string& name) {
  for (const auto& e : component_table()) {
    if (e.descriptor.name == name) return &e;
  }
  return nullptr;
}

}  // namespace

const std::vector<ParameterDescriptor>& node_parameter_descriptors() {
  static const std::vector<ParameterDescriptor> all = [] {
    std::vector<ParameterDescriptor> d = pipeline_parameter_descriptors();
    for (const auto& e : component_table()) d.push_back(e.descriptor);
    return d;
  }();
  return all;
}

const ParameterDescriptor* find_node_parameter(const std::string& name) {
  for (const auto& d : node_parameter_descriptors()) {
    if (d.name == name) return &d;
  }
  return nullptr;
}

ParameterValue get_node_parameter(const NodeParameters& params, const std::string& name) {
  if (const auto* entry = find_component_entry(name)) return entry->get(params.component);
  return get_parameter(params.pipeline, name);  // throws for unknown names
}

NodeParameters apply_node_parameters(const NodeParameters& base, const std::vector<ParameterAssignment>& batch,
                                     ReadOnly read_only) {
  NodeParameters out = base;
  std::vector<ParameterAssignment> pipeline_batch;
  for (const auto& a : batch) {
    const ComponentEntry* entry = find_component_entry(a.name);
    if (entry == nullptr) {
      pipeline_batch.push_back(a);
      continue;
    }
    if (entry->descriptor.read_only && read_only == ReadOnly::kRefuse) {
      throw ParameterError(a.name, "is read-only (set it in the parameter file or at start)");
    }
    const ParameterValue value = check_value(entry->descriptor, a.value);
    if (entry->descriptor.type == ParameterType::kString && std::get<std::string>(value).empty()) {
      throw ParameterError(a.name, "a topic name cannot be empty");
    }
    entry->set(out.component, value);
  }
  out.pipeline = apply_parameters(base.pipeline, pipeline_batch, read_only);
  return out;
}

namespace {
std::string strip_slashes(std::string text) {
  while (!text.empty() && text.front() == '/') text.erase(text.begin());
  while (!text.empty() && text.back() == '/') text.pop_back();
  return text;
}
}  // namespace

std::string namespaced_topic(const std::string& node_namespace, const std::string& name) {
  const std::string ns = strip_slashes(node_namespace);
  return ns.empty() ? name : ns + "/" + strip_slashes(name);
}

std::string fully_qualified_node_name(const std::string& node_namespace, const std::string& node_name) {
  return "/" + namespaced_topic(node_namespace, strip_slashes(node_name));
}

std::vector<std::string> changed_parameters(const NodeParameters& before, const NodeParameters& after) {
  std::vector<std::string> names;
  for (const auto& d : node_parameter_descriptors()) {
    if (get_node_parameter(before, d.name) != get_node_parameter(after, d.name)) names.push_back(d.name);
  }
  return names;
}

}  // namespace glassfuse
