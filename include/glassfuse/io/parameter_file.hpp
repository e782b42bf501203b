#pragma once
// Parameter files in the ROS 2 layout:
//   glassfuse:
//     ros__parameters:
//       preset: preset3
//       circularity: {threshold: 0.5}
// Nested maps flatten to dotted names ("circularity.threshold").
#include <stdexcept>
#include <string>
#include <vector>

#include "glassfuse/parameter_table.hpp"

namespace glassfuse::io {

// A file that cannot be read, parsed or applied; the message names the file, line and key.
class ParameterFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Every assignment under `<node>: ros__parameters:` (or `/**:`), typed from the YAML scalars:
// true/false -> bool, integers -> integer, other numbers -> double, the rest (or quoted) -> string.
std::vector<ParameterAssignment> read_parameter_file(const std::string& path, const std::string& node = "glassfuse");

// Parses "NAME=VALUE" overrides (the value typed as a YAML scalar would be).
ParameterAssignment parse_assignment(const std::string& text);

// The pipeline parameters of a file: defaults, then the file's values, validated as one batch.
// Unknown keys, wrong types and out-of-range values are refused.
PipelineParameters load_pipeline_parameters(const std::string& path);

}  // namespace glassfuse::io
