#include "glassfuse/io/frame_truth.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "glassfuse/io/dataset.hpp"

namespace glassfuse::io {

namespace fs = std::filesystem;

namespace {

using Truth = sim::FrameTruth;

// The file's columns after index and pane, in order: an integer or a real member each.
struct Column {
  const char* name;
  int Truth::*integer;
  double Truth::*real;
};
const Column kColumns[] = {
    {"pane_object", &Truth::pane_object, nullptr},
    {"glass_pixels", &Truth::glass_pixels, nullptr},
    {"distance_m", nullptr, &Truth::distance_m},
    {"axis_distance_m", nullptr, &Truth::axis_distance_m},
    {"yaw_deg", nullptr, &Truth::yaw_deg},
    {"pitch_deg", nullptr, &Truth::pitch_deg},
    {"speckle", nullptr, nullptr},  // 0/1
    {"speckle_u", nullptr, &Truth::speckle_u},
    {"speckle_v", nullptr, &Truth::speckle_v},
    {"speckle_radius_px", nullptr, &Truth::speckle_radius_px},
    {"speckle_core_px", nullptr, &Truth::speckle_core_px},
    {"speckle_valid_pixels", &Truth::speckle_valid_pixels, nullptr},
    {"speckle_saturated_pixels", &Truth::speckle_saturated_pixels, nullptr},
};

// Unknown values (no pane, no speckle) are empty fields.
std::string number(double value) {
  if (!std::isfinite(value)) return "";
  std::ostringstream out;
  out.precision(6);
  out << value;
  return out.str();
}

}  // namespace

void write_frame_truth(const std::string& dataset_dir, const std::vector<sim::FrameTruth>& rows) {
  const std::string path = (fs::path(dataset_dir) / "truth.csv").string();
  std::ofstream out(path);
  if (!out) throw DatasetError(path + ": cannot write");
  out << "index,pane";
  for (const Column& c : kColumns) out << ',' << c.name;
  out << '\n';
  for (const auto& t : rows) {
    if (t.pane.find_first_of(",\n\r") != std::string::npos) throw DatasetError(path + ": pane name '" + t.pane + "' has a comma or newline");
    out << t.index << ',' << t.pane;
    for (const Column& c : kColumns) {
      out << ',';
      if (c.integer) out << t.*c.integer;
      else if (c.real) out << number(t.*c.real);
      else out << (t.speckle ? 1 : 0);
    }
    out << '\n';
  }
  if (!out) throw DatasetError(path + ": write failed");
}

std::vector<sim::FrameTruth> read_frame_truth(const std::string& dataset_dir) {
  const std::string path = (fs::path(dataset_dir) / "truth.csv").string();
  std::vector<sim::FrameTruth> rows;
  std::ifstream in(path);
  if (!in) return rows;
  std::string line;
  int line_number = 0;
  std::map<std::string, size_t> column;
  auto fields_of = [](const std::string& text) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream s(text);
    while (std::getline(s, field, ',')) fields.push_back(field);
    if (!text.empty() && text.back() == ',') fields.emplace_back();
    return fields;
  };
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const auto fields = fields_of(line);
    auto fail = [&](const std::string& m) { throw DatasetError(path + ":" + std::to_string(line_number) + ": " + m); };
    if (column.empty()) {
      for (size_t i = 0; i < fields.size(); ++i) column[fields[i]] = i;
      for (const char* name : {"index", "pane"}) {
        if (column.count(name) == 0) fail(std::string("header lacks column '") + name + "'");
      }
      for (const Column& c : kColumns) {
        if (column.count(c.name) == 0) fail(std::string("header lacks column '") + c.name + "'");
      }
      continue;
    }
    auto text = [&](const char* name) -> const std::string& {
      const size_t i = column.at(name);
      if (i >= fields.size()) fail("too few fields");
      return fields[i];
    };
    auto real = [&](const char* name) {
      const std::string& t = text(name);
      if (t.empty()) return std::nan("");
      char* end = nullptr;
      const double value = std::strtod(t.c_str(), &end);
      if (end == t.c_str() || *end != '\0') fail(std::string(name) + " '" + t + "' is not a number");
      return value;
    };
    auto integer = [&](const char* name) {
      const double value = real(name);
      if (!std::isfinite(value) || value != std::floor(value)) fail(std::string(name) + " '" + text(name) + "' is not an integer");
      return static_cast<int>(value);
    };
    Truth t;
    t.index = integer("index");
    t.pane = text("pane");
    for (const Column& c : kColumns) {
      if (c.integer) t.*c.integer = integer(c.name);
      else if (c.real) t.*c.real = real(c.name);
      else t.speckle = integer(c.name) != 0;
    }
    rows.push_back(t);
  }
  if (column.empty()) throw DatasetError(path + ":1: empty file, expected header");
  return rows;
}

}  // namespace glassfuse::io
