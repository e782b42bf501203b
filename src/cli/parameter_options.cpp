#include "parameter_options.hpp"

#include "glassfuse/io/parameter_file.hpp"
#include "glassfuse/parameter_table.hpp"

namespace glassfuse::cli {

void ParameterOptions::add_to(CLI::App& command) {
  auto* preset_option = command.add_option("--preset", preset, "Paper preset: preset1, preset2 or preset3 (default)")
                            ->check(CLI::IsMember({"preset1", "preset2", "preset3"}));
  // --params as node and mapper spell it; --config, its old name here, still works.
  command.add_option("--params,--config", config, "Parameter file (ROS 2 layout: glassfuse: ros__parameters: ...)")
      ->check(CLI::ExistingFile)
      ->excludes(preset_option);
  command.add_option("--set", overrides,
                     "Override one parameter, NAME=VALUE (repeatable); the names, their ranges and what they do: "
                     "config/presets/*.yaml, docs/pipeline.md, docs/map.md");
}

PipelineParameters ParameterOptions::resolve() const {
  PipelineParameters params = config.empty() ? make_preset(preset.empty() ? "preset3" : preset)
                                             : io::load_pipeline_parameters(config);
  std::vector<ParameterAssignment> batch;
  for (const auto& text : overrides) batch.push_back(io::parse_assignment(text));
  return apply_parameters(params, batch);
}

}  // namespace glassfuse::cli
