#include "glassfuse/tools/suite.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <sstream>

#include "glassfuse/io/parameter_file.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/tools/offline.hpp"

namespace glassfuse::tools {

namespace fs = std::filesystem;

std::vector<SuiteRow> load_suite(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  std::vector<SuiteRow> rows;
  const fs::path base = fs::path(path).parent_path();
  for (const auto& node : root["rows"]) {
    auto fail = [&](const std::string& m) {
      throw std::runtime_error(path + ":" + std::to_string(node.Mark().line + 1) + ": " + m);
    };
    SuiteRow row;
    if (!node["id"] || !node["scenario"] || !node["label"]) fail("a row needs id, label and scenario");
    row.id = node["id"].as<std::string>();
    row.label = node["label"].as<std::string>();
    row.table = node["table"] ? node["table"].as<std::string>() : "extra";
    row.scenario = (base / node["scenario"].as<std::string>()).string();
    if (node["preset"]) row.preset = node["preset"].as<std::string>();
    if (const auto set = node["set"]) {
      for (const auto& item : set) {
        row.overrides.push_back(io::parse_assignment(item.first.as<std::string>() + "=" + item.second.as<std::string>()));
      }
    }
    if (const auto paper = node["paper"]) {
      row.paper = PaperNumbers{paper["precision"].as<double>(), paper["recall"].as<double>(), paper["miou"].as<double>()};
    }
    rows.push_back(row);
  }
  if (rows.empty()) throw std::runtime_error(path + ": no rows");
  return rows;
}

std::vector<SuiteResult> run_suite(const std::vector<SuiteRow>& rows, const SuiteOptions& options,
                                   const std::function<void(const std::string&)>& log) {
  std::vector<SuiteResult> results;
  std::map<std::string, std::string> simulated;  // scenario path -> dataset folder
  for (const SuiteRow& row : rows) {
    if (!options.only.empty() && std::find(options.only.begin(), options.only.end(), row.id) == options.only.end()) continue;
    auto found = simulated.find(row.scenario);
    if (found == simulated.end()) {
      sim::Scenario scenario = io::load_scenario(row.scenario);
      if (options.max_frames > 0) scenario.frames = std::min(scenario.frames, options.max_frames);
      const std::string dir = (fs::path(options.out_dir) / "datasets" / scenario.name).string();
      fs::remove_all(dir);
      if (log) log("simulate " + scenario.name);
      simulate_to_dataset(scenario, dir);
      found = simulated.emplace(row.scenario, dir).first;
    }
    const io::Dataset dataset = io::Dataset::open(found->second);
    const PipelineParameters params = apply_parameters(make_preset(row.preset), row.overrides);
    const std::string result_dir = (fs::path(options.out_dir) / "results" / row.id).string();
    fs::remove_all(result_dir);
    if (log) log("process " + row.id);
    const ProcessSummary summary = process_dataset(dataset, result_dir, params);
    SuiteResult result;
    result.row = row;
    result.scores = evaluate(dataset, result_dir);
    result.median_processing_us = summary.median_processing_us;
    if (options.figures) {
      result.figure = (fs::path(options.out_dir) / "figures" / (row.id + ".png")).string();
      write_figure(dataset, result_dir, result.figure);
    }
    results.push_back(result);
  }
  return results;
}

std::string format_table(const std::vector<SuiteResult>& results) {
  std::ostringstream out;
  char line[256];
  std::string table;
  for (const auto& r : results) {
    if (r.row.table != table) {
      table = r.row.table;
      std::snprintf(line, sizeof(line), "\n%-34s %-8s %6s %6s %6s   %6s %6s %6s   %8s %9s\n", ("[" + table + "]").c_str(),
                    "preset", "P %", "R %", "mIoU", "paperP", "paperR", "paperIoU", "FP frm", "depth mm");
      out << line;
    }
    const auto& s = r.scores;
    char paper[64] = "     -      -      -";
    if (r.row.paper) std::snprintf(paper, sizeof(paper), "%6.1f %6.1f %6.1f", r.row.paper->precision, r.row.paper->recall, r.row.paper->miou);
    char fp[32];
    std::snprintf(fp, sizeof(fp), "%d/%d", s.false_positive_frames, s.no_glass_frames);
    std::snprintf(line, sizeof(line), "%-34s %-8s %6.1f %6.1f %6.1f   %s   %8s %9.1f\n", r.row.label.c_str(),
                  r.row.preset.c_str(), 100 * s.precision, 100 * s.recall, 100 * s.miou, paper, fp,
                  1000 * s.depth_median_error_m);
    out << line;
  }
  return out.str();
}

std::string format_json(const std::vector<SuiteResult>& results) {
  std::ostringstream out;
  out << "[\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    const auto& s = r.scores;
    out << "  {\"id\": \"" << r.row.id << "\", \"table\": \"" << r.row.table << "\", \"label\": \"" << r.row.label
        << "\", \"preset\": \"" << r.row.preset << "\", \"precision\": " << s.precision << ", \"recall\": " << s.recall
        << ", \"miou\": " << s.miou << ", \"frames\": " << s.frames << ", \"no_glass_frames\": " << s.no_glass_frames
        << ", \"false_positive_frames\": " << s.false_positive_frames
        << ", \"depth_median_error_m\": " << s.depth_median_error_m << ", \"median_processing_us\": " << r.median_processing_us;
    if (r.row.paper) {
      out << ", \"paper\": {\"precision\": " << r.row.paper->precision << ", \"recall\": " << r.row.paper->recall
          << ", \"miou\": " << r.row.paper->miou << "}";
    }
    out << ", \"figure\": \"" << r.figure << "\"}" << (i + 1 < results.size() ? "," : "") << "\n";
  }
  out << "]\n";
  return out.str();
}

}  // namespace glassfuse::tools
