#pragma once
// Names, types, ranges and descriptions of every pipeline parameter, as rclcpp declares them, and
// typed get/set by name. The YAML loader and the component's parameter service both use this.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "glassfuse/pipeline_parameters.hpp"

namespace glassfuse {

enum class ParameterType { kBool, kInteger, kDouble, kString };
const char* parameter_type_name(ParameterType type);

using ParameterValue = std::variant<bool, int64_t, double, std::string>;
std::string to_string(const ParameterValue& value);

struct ParameterDescriptor {
  std::string name;
  ParameterType type = ParameterType::kDouble;
  std::string description;
  bool read_only = false;
  bool has_range = false;
  double min = 0, max = 0, step = 0;     // inclusive; step 0 = any
  std::vector<std::string> choices;      // kString: allowed values, empty = any
};

// A named value to apply, e.g. from a YAML file or a `param set` request.
struct ParameterAssignment {
  std::string name;
  ParameterValue value;
};

const std::vector<ParameterDescriptor>& pipeline_parameter_descriptors();
const ParameterDescriptor* find_pipeline_parameter(const std::string& name);

ParameterValue get_parameter(const PipelineParameters& params, const std::string& name);

// Checks a value against a descriptor (type, range, step, choices). Integers are accepted for
// doubles. Throws ParameterError naming the parameter, the value and what is allowed.
ParameterValue check_value(const ParameterDescriptor& descriptor, const ParameterValue& value);

// Who applies a batch: start-up (a parameter file, the command line, a suite row) may set read-only
// parameters; a runtime request (the parameter service) may not.
enum class ReadOnly { kRefuse, kAllow };

// Applies a batch to a copy of `base` and validates the result as a whole: a "preset" in the batch
// is applied first, then the other values in order. Throws ParameterError; `base` never changes.
// A read-only name under kRefuse is refused before its value is looked at (map.prior_file: a remote
// caller learns nothing about the path it sent).
PipelineParameters apply_parameters(const PipelineParameters& base, const std::vector<ParameterAssignment>& batch,
                                    ReadOnly read_only = ReadOnly::kAllow);

}  // namespace glassfuse
