#pragma once
// --preset / --params (alias --config) / --set, shared by the commands that run the pipeline.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "glassfuse/pipeline_parameters.hpp"

namespace glassfuse::cli {

struct ParameterOptions {
  std::string preset;
  std::string config;
  std::vector<std::string> overrides;

  void add_to(CLI::App& command);
  // The validated parameters; throws with a message naming the file or parameter.
  PipelineParameters resolve() const;
};

}  // namespace glassfuse::cli
