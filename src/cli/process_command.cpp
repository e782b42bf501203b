// `glassfuse process DATASET --out RESULT [--preset NAME | --params FILE] [--set NAME=VALUE] [--prior-map MAP]`
#include <cstdio>
#include <iostream>

#include "glassfuse/parameter_table.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/speckle_size.hpp"

#include "commands.hpp"
#include "glassfuse/io/map_file.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/io/safe_paths.hpp"
#include "glassfuse/parameter_table.hpp"
#include "glassfuse/tools/offline.hpp"
#include "parameter_options.hpp"
#include "progress.hpp"

namespace glassfuse::cli {

void add_process_command(CLI::App& app) {
  struct Options {
    std::string dataset, out, prior_map;
    ParameterOptions parameters;
    bool explain = false, overwrite = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("process", "Run the pipeline over a dataset folder, as the node would, into a result folder");
  cmd->add_option("dataset", o->dataset, "Dataset folder (docs/dataset.md)")->required()->check(CLI::ExistingDirectory);
  cmd->add_option("--out", o->out, "Result folder to write (created; must be new or empty, see --overwrite)")->required();
  o->parameters.add_to(*cmd);
  add_overwrite_flag(*cmd, o->overwrite);
  cmd->add_option("--prior-map", o->prior_map,
                  "Start the pane map from this map.yaml of an earlier flight (record's or process's; sets "
                  "map.prior_file, docs/map.md)");
  cmd->add_flag("--explain", o->explain, "Print every frame's sonar status and speckle candidates with their fate (each blob measured in full, also those refused as not islands: a little slower, the same outputs)");
  cmd->callback([o] {
    PipelineParameters params = o->parameters.resolve();
    if (!o->prior_map.empty()) params = apply_parameters(params, {{"map.prior_file", o->prior_map}});
    const io::Dataset dataset = io::Dataset::open(o->dataset);
    io::require_depth_frames(dataset, "process");
    // Every input is valid before the output folder is touched.
    std::vector<std::string> inputs{o->dataset, o->parameters.config};
    if (!params.map.prior_file.empty()) {
      io::read_map_file(params.map.prior_file);
      inputs.push_back(params.map.prior_file);
    }
    io::OutputFolder out(o->out, inputs, o->overwrite);
    ProgressBar bar("process");
    tools::FrameObserver explain;
    if (o->explain) {
      explain = [](const io::DatasetFrame& frame, const PipelineResult& r) {
        // A range only when used: "invalid" is also the MB1020's "no echo" (its maximum range).
        char sonar[48];
        if (r.sonar == SonarStatus::kUsed) std::snprintf(sonar, sizeof sonar, "used %.3f m", r.sonar_range_m);
        else std::snprintf(sonar, sizeof sonar, "%s%s", sonar_status_name(r.sonar),
                           r.sonar == SonarStatus::kInvalid ? " (no echo, or out of its limits)" : "");
        std::printf("frame %lld sonar %s, expected radius %.1f px, %d scales, amplitude %s, %d core px, %zu candidates, "
                    "%zu detections\n",
                    static_cast<long long>(frame.index), sonar, r.expected_radius_px, r.scales_scored,
                    amplitude_status_name(r.amplitude), r.core_pixels, r.candidates.size(), r.detections.size());
        for (const auto& c : r.candidates) {
          char tilt[16] = "-";  // the incidence angle, when the blob's returns fixed a plane
          if (c.incidence.measured) std::snprintf(tilt, sizeof tilt, "%.0f", c.incidence.angle_deg);
          // A core's candidate: the disk about it (radius), and the fringe its empty space starts at.
          char source[40] = "";
          if (c.from_core) std::snprintf(source, sizeof source, " core, fringe %.1f", c.disk.fringe_radius_px);
          std::printf("  (%6.1f, %6.1f) r_B %2d%s disk %.2f ring %.2f radius %.1f C %.2f tilt %s empty %.2f depth %.2f -> %s\n",
                      c.pixel.x, c.pixel.y, c.kernel_radius, source, c.disk_score, c.ring_score, speckle_radius_px(c.blob),
                      c.blob.circularity, tilt, c.empty_ratio, c.blob.depth_m, candidate_outcome_name(c.outcome));
        }
      };
    }
    const auto summary = tools::process_dataset(dataset, o->out, params, std::ref(bar), explain);
    out.commit();
    std::cout << "processed " << summary.frames << " frames (" << summary.frames_with_detections
              << " with glass, sonar used in " << summary.sonar_used << "), median " << summary.median_processing_us
              << " us/frame -> " << o->out << "\n";
    if (summary.frames_with_pose > 0) {
      std::cout << "map: pose in " << summary.frames_with_pose << " frames, glass added in " << summary.frames_map_filled
                << ", " << summary.panes_confirmed << " panes confirmed ("
                << summary.prior_panes_loaded << " loaded from the prior map, " << summary.prior_panes_dropped
                << " of them dropped), " << summary.opening_observations << " observations from wall openings ("
                << summary.openings_heard_through << " openings the sonar heard through, " << summary.panes_heard_past
                << " panes not drawn where it heard past them), " << summary.panes_refuted
                << " found diffuse by parallax (" << summary.detections_retracted << " detections taken back), median "
                << summary.median_map_us
                << " us/frame\n";
    }
  });
}

}  // namespace glassfuse::cli
