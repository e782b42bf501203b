// `glassfuse simulate SCENARIO.yaml --out DIR`
#include <iostream>

#include "commands.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/tools/offline.hpp"
#include "progress.hpp"

namespace glassfuse::cli {

void add_simulate_command(CLI::App& app) {
  struct Options {
    std::string scenario, out;
    int frames = 0;
    long long seed = -1;
    bool overwrite = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("simulate", "Render a ToF + sonar flight from a scenario file into a dataset folder");
  cmd->add_option("scenario", o->scenario, "Scenario file (config/scenarios/*.yaml)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Dataset folder to write (created; must be new or empty, see --overwrite)")->required();
  add_overwrite_flag(*cmd, o->overwrite);
  cmd->add_option("--frames", o->frames, "Render only the first N frames")->check(CLI::PositiveNumber);
  cmd->add_option("--seed", o->seed, "Override the scenario's seed")->check(CLI::NonNegativeNumber);
  cmd->callback([o] {
    sim::Scenario scenario = io::load_scenario(o->scenario);
    if (o->frames > 0) scenario.frames = std::min(scenario.frames, o->frames);
    if (o->seed >= 0) scenario.seed = static_cast<uint64_t>(o->seed);
    io::OutputFolder out(o->out, {o->scenario}, o->overwrite);
    ProgressBar bar("simulate " + scenario.name);
    const size_t frames = tools::simulate_to_dataset(scenario, o->out, std::ref(bar));
    out.commit();
    std::cout << "simulated " << scenario.name << ": " << frames << " frames -> " << o->out << "\n";
  });
}

}  // namespace glassfuse::cli
