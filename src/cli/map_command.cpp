// `glassfuse map DATASET [--result RESULT] --out DIR`: occupancy maps of a flight from the raw and the
// fused depth (OctoMap .bt), their figures, and their scores against the scene (docs/mapping.md).
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "commands.hpp"
#include "glassfuse/io/dataset_id.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/tools/occupancy_build.hpp"
#include "parameter_options.hpp"
#include "progress.hpp"

namespace glassfuse::cli {

namespace {

void print_score(const char* name, const occupancy::MapScore& s) {
  std::printf("  %-9s glass coverage %5.1f %% (%zu of %zu cells)  opaque coverage %5.1f %% (%zu of %zu)  "
              "false occupancy %5.2f %% (%zu of %zu)\n",
              name, 100 * s.glass_coverage(), s.glass_covered, s.glass_cells, 100 * s.opaque_coverage(), s.opaque_covered,
              s.opaque_cells, 100 * s.false_occupancy(), s.false_occupied, s.occupied);
}

}  // namespace

void add_map_command(CLI::App& app) {
  struct Options {
    std::string dataset, result, out;
    ParameterOptions parameters;
    tools::OccupancyBuildOptions build;
    bool overwrite = false, force_pair = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "map", "Occupancy maps (OctoMap) of a flight from the raw and the fused depth, with figures and scores");
  cmd->add_option("dataset", o->dataset, "Dataset folder with poses.csv (docs/dataset.md)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--result", o->result,
                  "Result folder to map (process or record); without it the pipeline runs first, into DIR/result")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "Folder to write: baseline.bt, fused.bt, top.png, side.png, map_metrics.yaml")->required();
  o->parameters.add_to(*cmd);
  auto& p = o->build.params;
  cmd->add_option("--resolution", p.resolution_m, "Leaf size, m")->capture_default_str();
  cmd->add_option("--max-range", p.max_range_m, "Range beyond which a return only frees space, m (the ToF's)")
      ->capture_default_str();
  cmd->add_option("--stride", p.stride, "Use every n-th pixel in x and y")->capture_default_str();
  cmd->add_option("--no-return-stride", p.no_return_stride,
                  "Of pixels without a return, free the ray of every n-th only (a multiple of --stride)")
      ->capture_default_str();
  cmd->add_option("--max-pose-age", o->build.max_pose_age_s, "Skip a frame whose nearest pose is older, s")
      ->capture_default_str();
  add_overwrite_flag(*cmd, o->overwrite);
  cmd->add_flag("--force-pair", o->force_pair, "Use a result that names another dataset (RESULT/dataset_id) anyway");
  cmd->callback([o] {
    const std::string invalid = occupancy::validate(o->build.params);
    if (!invalid.empty()) throw CLI::ValidationError("map", invalid);
    if (!(o->build.max_pose_age_s > 0)) throw CLI::ValidationError("map", "--max-pose-age must be > 0");
    const io::Dataset dataset = io::Dataset::open(o->dataset);
    io::require_depth_frames(dataset, "map");
    if (dataset.poses().empty()) throw io::DatasetError(o->dataset + ": no poses.csv (a map needs the camera's poses)");
    const PipelineParameters params = o->parameters.resolve();
    if (!o->result.empty()) io::check_result_pair(dataset, o->result, o->force_pair);
    // Removed again (OUT/result with it) if anything below refuses: no partial output.
    io::OutputFolder out(o->out, {o->dataset, o->result, o->parameters.config}, o->overwrite);
    std::filesystem::create_directories(o->out);
    std::string result = o->result;
    if (result.empty()) {
      result = (std::filesystem::path(o->out) / "result").string();
      ProgressBar bar("process");
      tools::process_dataset(dataset, result, params, std::ref(bar));
    }
    ProgressBar bar("map");
    const auto maps = tools::build_occupancy_maps(dataset, result, o->build, std::ref(bar));
    tools::write_occupancy_outputs(maps, o->out, o->build);
    out.commit();
    std::printf("mapped %zu frames (%zu without a pose, %zu without a result skipped), median %.1f ms per frame and map "
                "at %.2f m, stride %d -> %s\n",
                maps.frames, maps.frames_without_pose, maps.frames_without_result, maps.median_integrate_us * 1e-3,
                o->build.params.resolution_m, o->build.params.stride, o->out.c_str());
    if (maps.baseline_score && maps.fused_score) {
      print_score("baseline", *maps.baseline_score);
      print_score("fused", *maps.fused_score);
    } else {
      std::printf("  no scene.yaml in the dataset: no scores (a simulated dataset has one)\n");
    }
  });
}

}  // namespace glassfuse::cli
