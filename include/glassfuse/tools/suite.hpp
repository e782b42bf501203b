#pragma once
// The evaluation suite (config/scenarios/suite.yaml): which scenario, preset and overrides reproduce
// which row of the paper's tables, and the paper's numbers for that row.
#include <optional>
#include <string>
#include <vector>

#include "glassfuse/parameter_table.hpp"
#include "glassfuse/tools/evaluation.hpp"

namespace glassfuse::tools {

struct PaperNumbers {
  double precision = 0, recall = 0, miou = 0;  // percent
};

struct SuiteRow {
  std::string id;        // folder name of its result
  std::string table;     // "detection", "mapping", "ablation", "extra"
  std::string label;
  std::string scenario;  // path, resolved against the suite file's folder
  std::string preset = "preset3";
  std::vector<ParameterAssignment> overrides;
  std::optional<PaperNumbers> paper;
};

std::vector<SuiteRow> load_suite(const std::string& path);

struct SuiteResult {
  SuiteRow row;
  Scores scores;
  std::string figure;  // PNG path, empty if none was drawn
  double median_processing_us = 0;
};

struct SuiteOptions {
  std::string out_dir = "results/eval";
  int max_frames = 0;          // 0 = the scenarios' own length
  std::vector<std::string> only;  // row ids; empty = all
  bool figures = true;
};

// Simulates each scenario once, processes it per row, scores it and draws its figure.
std::vector<SuiteResult> run_suite(const std::vector<SuiteRow>& rows, const SuiteOptions& options,
                                   const std::function<void(const std::string&)>& log = {});

std::string format_table(const std::vector<SuiteResult>& results);
std::string format_json(const std::vector<SuiteResult>& results);

}  // namespace glassfuse::tools
