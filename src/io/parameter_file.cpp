#include "glassfuse/io/parameter_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "glassfuse/errors.hpp"
#include "glassfuse/io/yaml_limits.hpp"

namespace glassfuse::io {

namespace {

ParameterValue scalar_value(const std::string& text, bool quoted) {
  if (quoted) return text;
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  if (!text.empty()) {
    char* end = nullptr;
    errno = 0;
    const long long integer = std::strtoll(text.c_str(), &end, 10);
    if (errno == 0 && end == text.c_str() + text.size()) return static_cast<int64_t>(integer);
    errno = 0;
    const double number = std::strtod(text.c_str(), &end);
    if (errno == 0 && end == text.c_str() + text.size()) return number;
  }
  return text;
}

std::string where(const std::string& path, const YAML::Node& node) {
  return path + ":" + std::to_string(node.Mark().line + 1);
}

void flatten(const std::string& path, const YAML::Node& node, const std::string& prefix,
             std::vector<ParameterAssignment>& out) {
  for (const auto& item : node) {
    const std::string key = item.first.as<std::string>();
    const std::string name = prefix.empty() ? key : prefix + "." + key;
    const YAML::Node& value = item.second;
    if (value.IsMap()) {
      flatten(path, value, name, out);
    } else if (value.IsScalar()) {
      out.push_back({name, scalar_value(value.Scalar(), value.Tag() == "!")});
    } else {
      throw ParameterFileError(where(path, value) + ": '" + name + "' must be a scalar or a map");
    }
  }
}

}  // namespace

std::vector<ParameterAssignment> read_parameter_file(const std::string& path, const std::string& node) {
  if (!std::filesystem::is_regular_file(path)) throw ParameterFileError(path + ": cannot open parameter file");
  YAML::Node root;
  try {
    root = load_yaml_file(path);
  } catch (const YAML::Exception& e) {
    throw ParameterFileError(path + ":" + std::to_string(e.mark.line + 1) + ": not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) throw ParameterFileError(path + ": expected '" + node + ": ros__parameters: {...}'");
  YAML::Node section = root[node];
  if (!section) section = root["/**"];
  if (!section || !section.IsMap() || !section["ros__parameters"] || !section["ros__parameters"].IsMap()) {
    throw ParameterFileError(path + ": expected '" + node + ": ros__parameters: {...}' (ROS 2 parameter file layout)");
  }
  std::vector<ParameterAssignment> out;
  flatten(path, section["ros__parameters"], "", out);
  return out;
}

ParameterAssignment parse_assignment(const std::string& text) {
  const auto equals = text.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw ParameterError(text, "expected NAME=VALUE");
  }
  return {text.substr(0, equals), scalar_value(text.substr(equals + 1), false)};
}

PipelineParameters load_pipeline_parameters(const std::string& path) {
  const auto batch = read_parameter_file(path);
  try {
    return apply_parameters(PipelineParameters{}, batch);
  } catch (const ParameterError& e) {
    throw ParameterFileError(path + ": " + e.what());
  }
}

}  // namespace glassfuse::io
