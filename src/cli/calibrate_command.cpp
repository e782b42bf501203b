// `glassfuse calibrate-speckle DATASET [--write FILE]`: fit the speckle radius law from a recording.
#include <cstdio>
#include <fstream>
#include <iostream>

#include "commands.hpp"
#include "glassfuse/io/atomic_file.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/tools/speckle_calibration.hpp"
#include "parameter_options.hpp"
#include "progress.hpp"

namespace glassfuse::cli {

void add_calibrate_command(CLI::App& app) {
  struct Options {
    std::string dataset, write;
    ParameterOptions parameters;
    bool list = false, overwrite = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "calibrate-speckle",
      "Fit the speckle radius law (speckle.radius_at_1m_px, radius_exponent, radius_tolerance) from the confirmed "
      "speckles of a recording: approach a pane head-on over 0.5-3 m, record, run this");
  cmd->add_option("dataset", o->dataset, "Dataset folder (docs/dataset.md)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--write", o->write, "Also write the fitted values as a parameter file (ROS 2 layout; must not exist, see --overwrite)");
  cmd->add_flag("--overwrite", o->overwrite, "Replace an existing --write file");
  cmd->add_flag("--list", o->list, "Print every speckle used (frame, distance, radius)");
  o->parameters.add_to(*cmd);
  cmd->callback([o] {
    const PipelineParameters params = o->parameters.resolve();
    const io::Dataset dataset = io::Dataset::open(o->dataset);
    io::require_depth_frames(dataset, "calibrate-speckle");
    if (!o->write.empty()) io::check_output_file(o->write, {o->dataset, o->parameters.config}, o->overwrite);
    ProgressBar bar("calibrate");
    const auto observations = tools::collect_speckles(dataset, params, std::ref(bar));
    if (o->list) {
      std::printf("frame  distance_m  radius_px  sonar_m\n");
      for (const auto& s : observations) {
        std::printf("%5d  %10.3f  %9.1f  %7.3f\n", s.frame_index, s.distance_m, s.radius_px, s.sonar_range_m);
      }
    }
    const auto fit = tools::fit_radius_law(observations, params.speckle.radius_exponent);
    if (!fit.ok) {
      std::cerr << "calibrate-speckle: " << fit.message << "\n";
      throw CLI::RuntimeError(1);
    }
    std::printf("%zu speckles at %.2f-%.2f m: radius = %.1f px * d^-%.3f (rms %.1f %% in radius)\n",
                fit.observations, fit.min_distance_m, fit.max_distance_m, fit.radius_at_1m_px, fit.exponent,
                100.0 * (std::exp(fit.log_rms) - 1.0));
    if (!fit.message.empty()) std::printf("note: %s\n", fit.message.c_str());
    const std::string yaml = "glassfuse:\n  ros__parameters:\n    speckle:\n      radius_at_1m_px: " +
                             std::to_string(fit.radius_at_1m_px) + "\n      radius_exponent: " +
                             std::to_string(fit.exponent) + "\n      radius_tolerance: " +
                             std::to_string(fit.tolerance) + "\n";
    std::cout << yaml;
    if (!o->write.empty()) {
      io::write_file_atomically(o->write, "# Fitted by glassfuse calibrate-speckle " + o->dataset + "\n" + yaml);
      std::cout << "wrote " << o->write << "\n";
    }
  });
}

}  // namespace glassfuse::cli
