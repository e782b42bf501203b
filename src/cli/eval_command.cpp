// `glassfuse eval`: the paper's tables on the simulated suite, or one dataset/result pair.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "commands.hpp"
#include "glassfuse/io/map_file.hpp"
#include "glassfuse/io/dataset_id.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/io/safe_paths.hpp"
#include "glassfuse/median.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/suite.hpp"

namespace glassfuse::cli {

void add_eval_command(CLI::App& app) {
  struct Options {
    std::string suite = std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/suite.yaml";
    std::string out = "results/eval";
    std::string dataset, result, figure, bins;
    double bin_width = 0;
    std::vector<std::string> only;
    bool missing_as_empty = false;
    int frames = 0;
    bool json = false, no_figures = false, no_maps = false, force_pair = false, overwrite = false;
  };
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("eval",
                                 "Score results against ground truth: the paper's tables on the simulated suite "
                                 "(default), or --dataset D --result R");
  cmd->add_option("--suite", o->suite, "Suite file: rows of scenario, preset, overrides, paper numbers")->check(CLI::ExistingFile);
  cmd->add_option("--out", o->out, "Folder for datasets, results and figures");
  cmd->add_option("--only", o->only, "Run only these row ids (comma-separated or repeated)")->delimiter(',');
  cmd->add_flag("--missing-as-empty", o->missing_as_empty,
                "With --result: score frames without a result as 'no glass predicted' (a `glassfuse record` "
                "of a node that dropped frames) instead of refusing the result");
  cmd->add_option("--frames", o->frames, "Simulate only the first N frames of each scenario")->check(CLI::PositiveNumber);
  auto* dataset = cmd->add_option("--dataset", o->dataset, "Score one dataset folder...")->check(CLI::ExistingDirectory);
  cmd->add_option("--result", o->result, "...against this result folder")->check(CLI::ExistingDirectory)->needs(dataset);
  dataset->needs(cmd->get_option("--result"));
  cmd->add_option("--figure", o->figure, "With --dataset: also write this PNG figure (must not exist, see --overwrite)");
  cmd->add_flag("--overwrite", o->overwrite, "Replace an existing --figure file");
  cmd->add_flag("--force-pair", o->force_pair, "Use a result that names another dataset (RESULT/dataset_id) anyway");
  cmd->add_option("--bins", o->bins,
                  "With --dataset: also score per bin of the simulator's truth.csv: distance (m, perpendicular "
                  "to the pane), yaw or pitch (|deg| of the pane's normal in the camera frame)")
      ->check(CLI::IsMember({"distance", "yaw", "pitch"}));
  cmd->add_option("--bin-width", o->bin_width, "With --bins: bin width (default 0.5 m or 5 deg)")->check(CLI::PositiveNumber);
  cmd->add_flag("--json", o->json, "Print JSON instead of the table");
  cmd->add_flag("--no-figures", o->no_figures, "Skip the PNG figures");
  cmd->add_flag("--no-maps", o->no_maps, "Skip the occupancy maps of the mapping rows (the [map] table)");
  cmd->callback([o] {
    if (!o->dataset.empty()) {
      if (!o->figure.empty()) io::check_output_file(o->figure, {o->dataset, o->result}, o->overwrite);
      const io::Dataset dataset = io::Dataset::open(o->dataset);
      io::require_depth_frames(dataset, "eval");
      io::check_result_pair(dataset, o->result, o->force_pair);
      tools::SuiteResult r;
      r.row.id = r.row.label = o->dataset;
      r.row.table = "dataset";
      r.row.preset = "-";
      const auto missing = o->missing_as_empty ? tools::MissingResults::kCountAsEmpty : tools::MissingResults::kRefuse;
      const bool truth = std::any_of(dataset.frames().begin(), dataset.frames().end(),
                                     [](const io::DatasetFrame& f) { return !f.gt_mask.empty(); });
      if (!truth) {
        // Scores of 0/0/0 would read as "found nothing"; there is nothing to score against.
        const auto rows = io::read_result(o->result);
        const auto with_glass = std::count_if(rows.begin(), rows.end(), [](const io::ResultFrame& f) { return f.detections > 0; });
        if (!o->figure.empty()) tools::write_figure(dataset, o->result, o->figure);
        if (o->json) {
          std::string path;
          for (const char c : o->dataset) path += (c == '"' || c == '\\') ? std::string("\\") + c : std::string(1, c);
          std::cout << "{\"dataset\": \"" << path << "\", \"ground_truth\": false, \"frames\": " << rows.size()
                    << ", \"frames_with_glass\": " << with_glass << "}\n";
          return;
        }
        std::cout << "no ground truth in " << o->dataset << " (no frame has a gt_mask): precision, recall and mIoU "
                  << "cannot be scored\nresult: " << rows.size() << " frames, " << with_glass << " with glass found"
                  << (o->figure.empty() ? "" : "; figure " + o->figure) << "\n";
        return;
      }
      r.scores = tools::evaluate(dataset, o->result, missing);
      // What the result folder itself says: its rows' processing times, and the map it saved.
      std::vector<uint32_t> processing;
      for (const auto& row : io::read_result(o->result)) {
        if (row.processing_us > 0) processing.push_back(row.processing_us);
      }
      if (!processing.empty()) {
        r.median_processing_us = median_in_place(processing);
      }
      const std::string map_path = (std::filesystem::path(o->result) / "map.yaml").string();
      if (std::filesystem::exists(map_path)) {
        try {
          const io::MapFile map = io::read_map_file(map_path);
          r.panes_confirmed = static_cast<size_t>(std::count_if(map.panes.begin(), map.panes.end(), [](const auto& p) { return p.confirmed; }));
        } catch (const io::DatasetError& e) {
          std::cerr << "eval: " << e.what() << " (panes_confirmed left at 0)\n";
        }
      }
      if (!o->bins.empty()) {
        const tools::BinAxis axis = tools::parse_bin_axis(o->bins);
        r.row.bins = o->bins;
        r.binned = tools::evaluate_binned(dataset, o->result, axis,
                                          o->bin_width > 0 ? o->bin_width : (axis == tools::BinAxis::kDistance ? 0.5 : 5.0), missing);
      }
      if (!o->figure.empty()) {
        tools::write_figure(dataset, o->result, o->figure);
        r.figure = o->figure;
      }
      std::cout << (o->json ? tools::format_json({r}) : tools::format_table({r}) + tools::format_bin_tables({r}));
      if (!o->json && !o->figure.empty()) std::cout << "figure: " << o->figure << "\n";
      return;
    }
    // The suite's folder holds the scenario files it names; eval replaces its own subfolders of --out.
    io::check_not_an_input(o->out, {std::filesystem::path(o->suite).parent_path().string()});
    tools::SuiteOptions options;
    options.out_dir = o->out;
    options.max_frames = o->frames;
    options.only = o->only;
    options.figures = !o->no_figures;
    options.occupancy = !o->no_maps;
    const auto rows = tools::load_suite(o->suite);
    for (const auto& id : o->only) {
      const bool known = std::any_of(rows.begin(), rows.end(), [&](const tools::SuiteRow& r) { return r.id == id; });
      if (!known) throw std::runtime_error("eval: no row '" + id + "' in " + o->suite);
    }
    const auto results = tools::run_suite(rows, options, [&](const std::string& step) {
      if (!o->json) std::cerr << "eval: " << step << "\n";
    });
    if (o->json) {
      std::cout << tools::format_json(results);
      return;
    }
    std::cout << tools::format_table(results) << tools::format_map_table(results) << tools::format_bin_tables(results)
              << "\nfigures:\n";
    for (const auto& r : results) {
      if (!r.figure.empty()) std::cout << "  " << r.figure << "\n";
    }
    bool failing = false;
    for (const auto& r : results) {
      for (const auto& f : r.bin_figures) {
        if (!failing) std::cout << "figures of bins below R " << 100 * options.bin_recall_floor << " % or mIoU "
                                << 100 * options.bin_miou_floor << " %:\n";
        failing = true;
        std::cout << "  " << f << "\n";
      }
    }
  });
}

}  // namespace glassfuse::cli
