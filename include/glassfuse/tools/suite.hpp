#pragma once
// The evaluation suite (config/scenarios/suite.yaml): which scenario, preset and overrides reproduce
// which row of the paper's tables, and the paper's numbers for that row.
#include <optional>
#include <string>
#include <vector>

#include "glassfuse/occupancy/map_metric.hpp"
#include "glassfuse/parameter_table.hpp"
#include "glassfuse/sim/scenario.hpp"
#include "glassfuse/tools/evaluation.hpp"

namespace glassfuse::tools {

struct PaperNumbers {
  double precision = 0, recall = 0, miou = 0;  // percent
};

// One set of parameter overrides a row is run with, named for the tables (e.g. "speckle.scale_mode=fixed").
struct OverrideSet {
  std::string name;
  std::vector<ParameterAssignment> overrides;
};

struct SuiteRow {
  std::string id;        // folder name of its result
  std::string table;     // "detection", "mapping", "ablation", "extra"
  std::string label;
  std::string scenario;  // path, resolved against the suite file's folder
  std::string preset = "preset3";
  std::vector<ParameterAssignment> overrides;  // for every mode
  std::optional<PaperNumbers> paper;
  // Run the scenario once per set (on top of `overrides`) and report each; empty = once, as is.
  std::vector<OverrideSet> modes;
  // Also score per bin of the simulator's truth: "distance" (m), "yaw" or "pitch" (|deg|); empty = no bins.
  std::string bins;
  double bin_width = 0;  // 0: 0.5 m for distance, 5 deg for angles
  bool compare_map = false;  // also run with map.enabled false (default for table "mapping")
  std::optional<sim::OdometryModel> odometry;  // replaces the scenario's (e.g. a drift ablation)
  // A scenario flown first (same world frame), whose final map (map.yaml) this row starts from as
  // map.prior_file; empty = a map from scratch. Never the scored flight's own frames.
  std::string prior_scenario;
  // A `sensor:` map over the scenario's (YAML text; empty = the scenario's own): a row of a sweep of
  // the physical sensor model on a shared scene. Such a row gets its own dataset.
  std::string sensor_yaml;
  // Why the row is expected to fail (empty: it is not). Printed beside its scores; it stays in the suite.
  std::string expected_failure;
};

std::vector<SuiteRow> load_suite(const std::string& path);

struct SuiteResult {
  SuiteRow row;
  std::string mode;      // the override set's name; empty when the row has no modes
  Scores scores;
  std::optional<BinnedScores> binned;
  std::vector<std::string> bin_figures;  // figures of the bins below the floors
  std::string figure;  // PNG path, empty if none was drawn
  double median_processing_us = 0;
  std::optional<Scores> without_map;  // compare_map rows
  double median_map_us = 0;
  size_t panes_confirmed = 0;
  size_t prior_panes_loaded = 0, prior_panes_dropped = 0;  // prior_scenario rows
  std::optional<Scores> from_scratch;  // prior_scenario rows: the same flight with a map from scratch
  // Occupancy maps of the flight ("mapping" rows with poses, docs/mapping.md): from the raw depth,
  // the fused depth without the pane map, and the fused depth with it.
  struct MapScores {
    occupancy::MapScore baseline, fused, fused_with_map;
    bool with_map = false;  // fused_with_map is set (the row ran with the pane map)
    double median_integrate_us = 0;
  };
  std::optional<MapScores> occupancy;
};

struct SuiteOptions {
  std::string out_dir = "results/eval";
  int max_frames = 0;          // 0 = the scenarios' own length
  std::vector<std::string> only;  // row ids; empty = all
  bool figures = true;
  bool occupancy = true;  // occupancy maps and their scores for the "mapping" rows
  // A bin with glass is "failing", and gets a figure, below either floor (issue 9's targets).
  double bin_recall_floor = 0.9;
  double bin_miou_floor = 0.75;
};

// Simulates each scenario once, processes it per row, scores it and draws its figure.
std::vector<SuiteResult> run_suite(const std::vector<SuiteRow>& rows, const SuiteOptions& options,
                                   const std::function<void(const std::string&)>& log = {});

std::string format_table(const std::vector<SuiteResult>& results);
// The binned rows: per row, one line per bin with each mode's recall, mIoU, precision and outside share.
std::string format_bin_tables(const std::vector<SuiteResult>& results);
// The [map] table: per mapping row, glass and opaque coverage and false occupancy of each map.
std::string format_map_table(const std::vector<SuiteResult>& results);
std::string format_json(const std::vector<SuiteResult>& results);

}  // namespace glassfuse::tools
