#include "glassfuse/tools/suite.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cctype>
#include <cstdio>
#include <functional>
#include <filesystem>
#include <map>
#include <sstream>

#include "glassfuse/io/parameter_file.hpp"
#include "glassfuse/io/safe_paths.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/io/yaml_limits.hpp"
#include "glassfuse/tools/occupancy_build.hpp"
#include "glassfuse/tools/offline.hpp"

namespace glassfuse::tools {

namespace fs = std::filesystem;

namespace {

// eval replaces its own subfolders of --out (datasets/ROW, results/ROW, maps/ROW): under the one
// output rule (io/output_rule.hpp), so a folder of the user's of that name is refused, not removed.
void replace_own(const std::string& dir) {
  io::prepare_output_dir(dir, {}, /*overwrite=*/true);
  fs::remove_all(dir);
}

std::vector<ParameterAssignment> assignments_of(const YAML::Node& map) {
  std::vector<ParameterAssignment> out;
  for (const auto& item : map) {
    out.push_back(io::parse_assignment(item.first.as<std::string>() + "=" + item.second.as<std::string>()));
  }
  return out;
}

// A list of override maps; each is named by its assignments ("speckle.scale_mode=fixed"), "as is" if empty.
std::vector<OverrideSet> override_sets_of(const YAML::Node& list, const std::function<void(const std::string&)>& fail) {
  if (!list.IsSequence() || list.size() == 0) fail("modes must be a non-empty list of override maps");
  std::vector<OverrideSet> sets;
  for (const auto& item : list) {
    if (!item.IsMap()) fail("each mode must be a map of parameter: value");
    OverrideSet set;
    for (const auto& kv : item) {
      set.name += (set.name.empty() ? "" : ",") + kv.first.as<std::string>() + "=" + kv.second.as<std::string>();
    }
    if (set.name.empty()) set.name = "as is";
    set.overrides = assignments_of(item);
    sets.push_back(set);
  }
  return sets;
}

// A file-name-safe form of a mode's name.
std::string slug(const std::string& text) {
  std::string out;
  for (const char c : text) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
  return out;
}

// A row without modes runs once, as is.
std::vector<OverrideSet> modes_of(const SuiteRow& row) {
  return row.modes.empty() ? std::vector<OverrideSet>{OverrideSet{}} : row.modes;
}

// The row's preset, then its own overrides, then the mode's.
PipelineParameters parameters_of(const SuiteRow& row, const OverrideSet& mode) {
  std::vector<ParameterAssignment> all = row.overrides;
  all.insert(all.end(), mode.overrides.begin(), mode.overrides.end());
  return apply_parameters(make_preset(row.preset), all);
}

std::string row_label(const SuiteResult& r) {
  const std::string label = r.mode.empty() ? r.row.label : r.row.label + " [" + r.mode + "]";
  return r.row.expected_failure.empty() ? label : label + " (xfail)";
}

}  // namespace

std::vector<SuiteRow> load_suite(const std::string& path) {
  YAML::Node root;
  try {
    root = io::load_yaml_file(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  std::vector<SuiteRow> rows;
  const fs::path base = fs::path(path).parent_path();
  // Named lists of override sets that rows refer to by name (`modes: scale_modes`).
  std::map<std::string, std::vector<OverrideSet>> mode_sets;
  if (const auto sets = root["mode_sets"]) {
    for (const auto& item : sets) {
      mode_sets[item.first.as<std::string>()] = override_sets_of(item.second, [&](const std::string& m) {
        throw std::runtime_error(path + ":" + std::to_string(item.second.Mark().line + 1) + ": " + m);
      });
    }
  }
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
    if (node["prior_from"]) row.prior_scenario = (base / node["prior_from"].as<std::string>()).string();
    if (const auto set = node["set"]) row.overrides = assignments_of(set);
    row.compare_map = node["compare_map"] ? node["compare_map"].as<bool>() : row.table == "mapping";
    if (const auto odometry = node["odometry"]) {
      sim::OdometryModel m;
      for (const auto& item : odometry) {
        const auto key = item.first.as<std::string>();
        const double value = item.second.as<double>();
        if (key == "drift_fraction") m.drift_fraction = value;
        else if (key == "yaw_drift_deg_per_m") m.yaw_drift_deg_per_m = value;
        else if (key == "noise_m") m.noise_m = value;
        else if (key == "noise_deg") m.noise_deg = value;
        else fail("unknown odometry key '" + key + "'");
      }
      row.odometry = m;
    }
    if (const auto sensor = node["sensor"]) {
      try {
        sim::ToFSensorModel check;
        io::read_sensor_model(path + " row " + row.id, sensor, check);
      } catch (const std::exception& e) {
        fail(e.what());
      }
      row.sensor_yaml = YAML::Dump(sensor);
    }
    if (const auto expected = node["expected_failure"]) row.expected_failure = expected.as<std::string>();
    if (const auto paper = node["paper"]) {
      row.paper = PaperNumbers{paper["precision"].as<double>(), paper["recall"].as<double>(), paper["miou"].as<double>()};
    }
    if (const auto modes = node["modes"]) {
      if (modes.IsScalar()) {
        const auto found = mode_sets.find(modes.as<std::string>());
        if (found == mode_sets.end()) fail("no mode_sets entry '" + modes.as<std::string>() + "'");
        row.modes = found->second;
      } else {
        row.modes = override_sets_of(modes, fail);
      }
    }
    if (const auto bins = node["bins"]) {
      row.bins = bins.as<std::string>();
      try {
        parse_bin_axis(row.bins);
      } catch (const std::invalid_argument& e) {
        fail(e.what());
      }
    }
    if (const auto width = node["bin_width"]) {
      row.bin_width = width.as<double>();
      if (!(row.bin_width > 0)) fail("bin_width must be > 0");
    }
    // A typo in a parameter, value or preset is refused here, with the row's line, not after simulating.
    try {
      for (const OverrideSet& mode : modes_of(row)) parameters_of(row, mode);
    } catch (const std::exception& e) {
      fail(e.what());
    }
    rows.push_back(row);
  }
  if (rows.empty()) throw std::runtime_error(path + ": no rows");
  return rows;
}

namespace {

// Scores the maps of `result_dir` (and of `plain_dir`, the same flight without the pane map, if
// given) and writes the former's .bt files and figures into `maps_dir`.
SuiteResult::MapScores map_scores(const io::Dataset& dataset, const std::string& result_dir, const std::string& plain_dir,
                                  const std::string& maps_dir) {
  const OccupancyBuildOptions options;
  SuiteResult::MapScores scores;
  const OccupancyMaps with = build_occupancy_maps(dataset, result_dir, options);
  scores.median_integrate_us = with.median_integrate_us;
  if (!with.baseline_score) throw io::DatasetError(dataset.dir() + ": no scene.yaml to score the maps against");
  scores.baseline = *with.baseline_score;
  if (plain_dir.empty()) {
    scores.fused = *with.fused_score;
  } else {
    scores.fused_with_map = *with.fused_score;
    scores.with_map = true;
    scores.fused = *build_occupancy_maps(dataset, plain_dir, options).fused_score;
  }
  replace_own(maps_dir);
  fs::create_directories(maps_dir);
  write_occupancy_outputs(with, maps_dir, options);
  return scores;
}

}  // namespace

std::vector<SuiteResult> run_suite(const std::vector<SuiteRow>& rows, const SuiteOptions& options,
                                   const std::function<void(const std::string&)>& log) {
  std::vector<SuiteResult> results;
  std::map<std::string, std::string> simulated;  // scenario path (+ odometry row) -> dataset folder
  const auto selected = [&options](const SuiteRow& row) {
    return options.only.empty() || std::find(options.only.begin(), options.only.end(), row.id) != options.only.end();
  };
  const size_t total = static_cast<size_t>(std::count_if(rows.begin(), rows.end(), selected));
  const auto started = std::chrono::steady_clock::now();
  size_t done = 0;
  // Each step's line says which row of how many, and when the suite should end (from the rows so far).
  const std::function<void(const std::string&)> step_log = [&](const std::string& step) {
    if (!log) return;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    char prefix[64];
    if (done == 0) {
      std::snprintf(prefix, sizeof prefix, "row %zu of %zu: ", done + 1, total);
    } else {
      std::snprintf(prefix, sizeof prefix, "row %zu of %zu (ETA %.0f s): ", done + 1, total,
                    elapsed / static_cast<double>(done) * static_cast<double>(total - done));
    }
    log(prefix + step);
  };
  for (const SuiteRow& row : rows) {
    if (!selected(row)) continue;
    // A row with its own odometry model gets its own dataset: the poses differ, the frames do not.
    // So does a row with its own sensor model: the frames differ.
    auto simulate = [&](const std::string& path, const std::optional<sim::OdometryModel>& odometry) {
      const bool own = odometry || !row.sensor_yaml.empty();
      const std::string key = own ? path + "#" + row.id : path;
      auto found = simulated.find(key);
      if (found == simulated.end()) {
        sim::Scenario scenario = io::load_scenario(path);
        if (options.max_frames > 0) scenario.frames = std::min(scenario.frames, options.max_frames);
        if (odometry) scenario.odometry = *odometry;
        if (!row.sensor_yaml.empty()) io::read_sensor_model("row " + row.id, YAML::Load(row.sensor_yaml), scenario.sensor);
        const std::string name = own ? scenario.name + "_" + row.id : scenario.name;
        const std::string dir = (fs::path(options.out_dir) / "datasets" / name).string();
        replace_own(dir);
        step_log("simulate " + name);
        simulate_to_dataset(scenario, dir);
        found = simulated.emplace(key, dir).first;
      }
      return found->second;
    };
    const io::Dataset dataset = io::Dataset::open(simulate(row.scenario, row.odometry));
    const std::vector<OverrideSet> modes = modes_of(row);
    for (size_t m = 0; m < modes.size(); ++m) {
      PipelineParameters params = parameters_of(row, modes[m]);
      // Folder and figure names: the row's id, with the mode's name when it has modes.
      const std::string name = row.modes.empty() ? row.id : row.id + "-" + slug(modes[m].name);
      const std::string result_dir = (fs::path(options.out_dir) / "results" / name).string();
      replace_own(result_dir);
      std::optional<Scores> from_scratch;
      if (!row.prior_scenario.empty()) {
        // The earlier flight, from scratch with the same parameters: its final map is this row's prior.
        const io::Dataset earlier = io::Dataset::open(simulate(row.prior_scenario, std::nullopt));
        const std::string prior_dir = result_dir + "_prior_flight";
        replace_own(prior_dir);
        step_log("process " + name + ": the earlier flight " + earlier.dir());
        PipelineParameters scratch = params;
        scratch.map.prior_file.clear();
        process_dataset(earlier, prior_dir, scratch);
        params.map.prior_file = (fs::path(prior_dir) / "map.yaml").string();
        const std::string scratch_dir = result_dir + "_from_scratch";
        replace_own(scratch_dir);
        step_log("process " + name + " with a map from scratch");
        process_dataset(dataset, scratch_dir, scratch);
        from_scratch = evaluate(dataset, scratch_dir);
      }
      step_log("process " + row.id + (row.modes.empty() ? "" : " [" + modes[m].name + "]"));
      const ProcessSummary summary = process_dataset(dataset, result_dir, params);
      SuiteResult result;
      result.row = row;
      result.mode = modes[m].name;
      result.scores = evaluate(dataset, result_dir);
      result.median_processing_us = summary.median_processing_us;
      result.median_map_us = summary.median_map_us;
      result.panes_confirmed = summary.panes_confirmed;
      result.prior_panes_loaded = summary.prior_panes_loaded;
      result.prior_panes_dropped = summary.prior_panes_dropped;
      result.from_scratch = from_scratch;
      if (row.compare_map && params.map.enabled) {
        PipelineParameters without = params;
        without.map.enabled = false;
        const std::string plain_dir = result_dir + "_no_map";
        replace_own(plain_dir);
        step_log("process " + name + " without the map");
        process_dataset(dataset, plain_dir, without);
        result.without_map = evaluate(dataset, plain_dir);
      }
      if (options.occupancy && row.table == "mapping" && !dataset.poses().empty()) {
        step_log("occupancy maps " + name);
        result.occupancy = map_scores(dataset, result_dir, result.without_map ? result_dir + "_no_map" : "",
                                      (fs::path(options.out_dir) / "maps" / name).string());
      }
      if (options.figures) {
        result.figure = (fs::path(options.out_dir) / "figures" / (name + ".png")).string();
        write_figure(dataset, result_dir, result.figure);
      }
      if (!row.bins.empty()) {
        const BinAxis axis = parse_bin_axis(row.bins);
        const double width = row.bin_width > 0 ? row.bin_width : (axis == BinAxis::kDistance ? 0.5 : 5.0);
        result.binned = evaluate_binned(dataset, result_dir, axis, width);
        for (const BinScores& b : result.binned->bins) {
          const bool glass = !b.frames.empty() && b.scores.iou_frames > 0;
          const bool failing = glass && (b.scores.recall < options.bin_recall_floor || b.scores.miou < options.bin_miou_floor);
          if (!options.figures || !failing) continue;
          char range[64];
          std::snprintf(range, sizeof(range), "%s_%.1f-%.1f", bin_axis_name(axis), b.low, b.high);
          const std::string png = (fs::path(options.out_dir) / "figures" / "bins" / (name + "-" + range + ".png")).string();
          char title[160];
          std::snprintf(title, sizeof(title), "%s [%s] %s %.1f-%.1f %s: R %.0f%% mIoU %.0f%%", row.id.c_str(),
                        modes[m].name.c_str(), bin_axis_name(axis), b.low, b.high, bin_axis_unit(axis),
                        100 * b.scores.recall, 100 * b.scores.miou);
          write_figure_of(dataset, result_dir, png, b.frames, title);
          result.bin_figures.push_back(png);
        }
      }
      results.push_back(result);
    }
    ++done;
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
    std::snprintf(line, sizeof(line), "%-34s %-8s %6.1f %6.1f %6.1f   %s   %8s %9.1f\n", row_label(r).c_str(),
                  r.row.preset.c_str(), 100 * s.precision, 100 * s.recall, 100 * s.miou, paper, fp,
                  1000 * s.depth_median_error_m);
    out << line;
    auto beside = [&](const char* label, const Scores& w) {
      std::snprintf(fp, sizeof(fp), "%d/%d", w.false_positive_frames, w.no_glass_frames);
      std::snprintf(line, sizeof(line), "%-34s %-8s %6.1f %6.1f %6.1f   %20s   %8s %9.1f\n", label, "",
                    100 * w.precision, 100 * w.recall, 100 * w.miou, "", fp, 1000 * w.depth_median_error_m);
      out << line;
    };
    if (r.from_scratch) {
      beside("  ... map from scratch", *r.from_scratch);
      std::snprintf(line, sizeof(line), "%-34s %zu prior panes loaded, %zu of them dropped; %zu confirmed at the end\n",
                    "  ... prior map:", r.prior_panes_loaded, r.prior_panes_dropped, r.panes_confirmed);
      out << line;
    }
    if (r.without_map) beside("  ... without the map", *r.without_map);
  }
  return out.str();
}

std::string format_map_table(const std::vector<SuiteResult>& results) {
  std::ostringstream out;
  char line[256];
  bool header = false;
  for (const auto& r : results) {
    if (!r.occupancy) continue;
    if (!header) {
      std::snprintf(line, sizeof(line), "\n%-34s %-18s %8s %8s %9s %10s\n", "[map]", "map", "glass %", "opaque %",
                    "false %", "cells");
      out << line;
      header = true;
    }
    const auto& m = *r.occupancy;
    auto put = [&](const char* label, const char* which, const occupancy::MapScore& s) {
      std::snprintf(line, sizeof(line), "%-34s %-18s %8.1f %8.1f %9.2f %10zu\n", label, which, 100 * s.glass_coverage(),
                    100 * s.opaque_coverage(), 100 * s.false_occupancy(), s.occupied);
      out << line;
    };
    put(row_label(r).c_str(), "raw depth", m.baseline);
    put("", m.with_map ? "fused, no pane map" : "fused", m.fused);
    if (m.with_map) put("", "fused + pane map", m.fused_with_map);
  }
  return out.str();
}

std::string format_bin_tables(const std::vector<SuiteResult>& results) {
  std::ostringstream out;
  char line[512];
  for (size_t i = 0; i < results.size(); ++i) {
    if (!results[i].binned || (i > 0 && results[i - 1].row.id == results[i].row.id)) continue;
    // The row's results: one per mode, consecutive.
    std::vector<const SuiteResult*> modes;
    for (size_t j = i; j < results.size() && results[j].row.id == results[i].row.id; ++j) modes.push_back(&results[j]);
    const BinnedScores& first = *results[i].binned;
    out << "\n[" << results[i].row.id << "] " << results[i].row.label << ", by " << bin_axis_name(first.axis) << " ("
        << bin_axis_unit(first.axis) << "): per mode R % / mIoU % / P % / out %\n";
    if (!results[i].row.expected_failure.empty()) out << "  expected to fail: " << results[i].row.expected_failure << "\n";
    std::snprintf(line, sizeof(line), "%-11s %4s %4s", "bin", "frm", "spk");
    out << line;
    for (size_t m = 0; m < modes.size(); ++m) out << " | " << (modes[m]->mode.empty() ? "as is" : modes[m]->mode);
    out << "\n";
    for (size_t b = 0; b < first.bins.size(); ++b) {
      const BinScores& bin = first.bins[b];
      std::snprintf(line, sizeof(line), "%4.1f-%-6.1f %4zu %4d", bin.low, bin.high, bin.frames.size(), bin.speckle_frames);
      out << line;
      for (const SuiteResult* r : modes) {
        const BinScores& x = r->binned->bins[b];
        if (x.frames.empty()) {
          out << " |     -     -     -     -";
          continue;
        }
        std::snprintf(line, sizeof(line), " | %5.1f %5.1f %5.1f %5.1f", 100 * x.scores.recall, 100 * x.scores.miou,
                      100 * x.scores.precision, 100 * x.outside);
        out << line;
      }
      out << "\n";
    }
  }
  return out.str();
}

std::string format_json(const std::vector<SuiteResult>& results) {
  std::ostringstream out;
  out << "[\n";
  for (size_t i = 0; i < results.size(); ++i) {
    const auto& r = results[i];
    const auto& s = r.scores;
    out << "  {\"id\": \"" << r.row.id << "\", \"mode\": \"" << r.mode << "\", \"table\": \"" << r.row.table << "\", \"label\": \"" << r.row.label
        << "\", \"preset\": \"" << r.row.preset << "\", \"precision\": " << s.precision << ", \"recall\": " << s.recall
        << ", \"miou\": " << s.miou << ", \"frames\": " << s.frames << ", \"no_glass_frames\": " << s.no_glass_frames
        << ", \"false_positive_frames\": " << s.false_positive_frames
        << ", \"depth_median_error_m\": " << s.depth_median_error_m << ", \"median_processing_us\": " << r.median_processing_us
        << ", \"median_map_us\": " << r.median_map_us << ", \"panes_confirmed\": " << r.panes_confirmed
        << ", \"prior_panes_loaded\": " << r.prior_panes_loaded << ", \"prior_panes_dropped\": " << r.prior_panes_dropped;
    if (r.from_scratch) {
      const auto& w = *r.from_scratch;
      out << ", \"from_scratch\": {\"precision\": " << w.precision << ", \"recall\": " << w.recall << ", \"miou\": "
          << w.miou << ", \"false_positive_frames\": " << w.false_positive_frames << "}";
    }
    if (r.without_map) {
      const auto& w = *r.without_map;
      out << ", \"without_map\": {\"precision\": " << w.precision << ", \"recall\": " << w.recall << ", \"miou\": " << w.miou
          << ", \"false_positive_frames\": " << w.false_positive_frames << "}";
    }
    if (r.occupancy) {
      auto map = [&out](const char* name, const occupancy::MapScore& m) {
        out << ", \"" << name << "\": {\"glass_coverage\": " << m.glass_coverage() << ", \"opaque_coverage\": "
            << m.opaque_coverage() << ", \"false_occupancy\": " << m.false_occupancy() << ", \"occupied\": " << m.occupied
            << "}";
      };
      out << ", \"occupancy\": {\"median_integrate_us\": " << r.occupancy->median_integrate_us;
      map("raw", r.occupancy->baseline);
      map("fused", r.occupancy->fused);
      if (r.occupancy->with_map) map("fused_with_map", r.occupancy->fused_with_map);
      out << "}";
    }
    if (r.row.paper) {
      out << ", \"paper\": {\"precision\": " << r.row.paper->precision << ", \"recall\": " << r.row.paper->recall
          << ", \"miou\": " << r.row.paper->miou << "}";
    }
    if (r.binned) {
      out << ", \"bins\": {\"axis\": \"" << bin_axis_name(r.binned->axis) << "\", \"width\": " << r.binned->width << ", \"bins\": [";
      for (size_t b = 0; b < r.binned->bins.size(); ++b) {
        const BinScores& x = r.binned->bins[b];
        out << (b ? ", " : "") << "{\"low\": " << x.low << ", \"high\": " << x.high << ", \"frames\": " << x.frames.size()
            << ", \"speckle_frames\": " << x.speckle_frames << ", \"precision\": " << x.scores.precision
            << ", \"recall\": " << x.scores.recall << ", \"miou\": " << x.scores.miou << ", \"outside\": " << x.outside
            << ", \"worst_outside\": " << x.worst_outside << "}";
      }
      out << "]}";
    }
    out << ", \"figure\": \"" << r.figure << "\"}" << (i + 1 < results.size() ? "," : "") << "\n";
  }
  out << "]\n";
  return out.str();
}

}  // namespace glassfuse::tools
