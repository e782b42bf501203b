#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

#include "glassfuse/errors.hpp"
#include "glassfuse/io/parameter_file.hpp"

namespace glassfuse::test {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& path) {
  try {
    io::load_pipeline_parameters(path);
  } catch (const io::ParameterFileError& e) {
    return e.what();
  }
  return "";
}

TEST(ParameterFile, ShippedPresetFilesEqualThePresetsInCode) {
  for (const std::string name : {"preset1", "preset2", "preset3"}) {
    const auto loaded = io::load_pipeline_parameters(std::string(GLASSFUSE_CONFIG_DIR) + "/presets/" + name + ".yaml");
    const auto expected = make_preset(name);
    for (const auto& d : pipeline_parameter_descriptors()) {
      EXPECT_EQ(get_parameter(loaded, d.name), get_parameter(expected, d.name)) << name << " " << d.name;
    }
    // Every parameter is spelled out in the file.
    EXPECT_EQ(io::read_parameter_file(std::string(GLASSFUSE_CONFIG_DIR) + "/presets/" + name + ".yaml").size(),
              pipeline_parameter_descriptors().size());
  }
}

TEST(ParameterFile, NestedAndDottedKeysBothWork) {
  const auto p = io::load_pipeline_parameters(write_temp("nested.yaml",
      "glassfuse:\n  ros__parameters:\n    circularity:\n      threshold: 0.6\n    tracker.required_count: 2\n"));
  EXPECT_DOUBLE_EQ(p.circularity.threshold, 0.6);
  EXPECT_EQ(p.tracker.required_count, 2);
}

TEST(ParameterFile, RefusesUnknownKeysWrongTypesAndRanges) {
  EXPECT_EQ(error_of(write_temp("unknown.yaml", "glassfuse:\n  ros__parameters:\n    circularty:\n      threshold: 0.6\n")),
            ::testing::TempDir() + "unknown.yaml: circularty.threshold: no such parameter; did you mean 'circularity.threshold'?");
  EXPECT_EQ(error_of(write_temp("type.yaml", "glassfuse:\n  ros__parameters:\n    sonar:\n      enabled: \"yes\"\n")),
            ::testing::TempDir() + "type.yaml: sonar.enabled: 'yes' is not a bool");
  EXPECT_EQ(error_of(write_temp("range.yaml", "glassfuse:\n  ros__parameters:\n    empty_space:\n      threshold: 7\n")),
            ::testing::TempDir() + "range.yaml: empty_space.threshold: 7 is outside [0, 1]");
  EXPECT_EQ(error_of(write_temp("cross.yaml", "glassfuse:\n  ros__parameters:\n    speckle: {r_in: 21, r_out: 21}\n")),
            ::testing::TempDir() + "cross.yaml: speckle.r_in: 21 must be < speckle.r_out (21)");
}

TEST(ParameterFile, RefusesBrokenFilesNamingFileAndLine) {
  EXPECT_EQ(error_of(::testing::TempDir() + "missing.yaml"), ::testing::TempDir() + "missing.yaml: cannot open parameter file");
  const std::string bad = error_of(write_temp("bad.yaml", "glassfuse:\n  ros__parameters:\n    a: [1, 2\n"));
  EXPECT_NE(bad.find("bad.yaml:"), std::string::npos) << bad;
  EXPECT_NE(bad.find("not valid YAML"), std::string::npos) << bad;
  EXPECT_NE(error_of(write_temp("layout.yaml", "circularity: {threshold: 0.5}\n")).find("ROS 2 parameter file layout"),
            std::string::npos);
  EXPECT_NE(error_of(write_temp("list.yaml", "glassfuse:\n  ros__parameters:\n    roi: [1, 2]\n")).find("list.yaml:3"),
            std::string::npos);
}

TEST(ParameterFile, OverridesParseAsTypedScalars) {
  EXPECT_EQ(io::parse_assignment("tracker.required_count=3").value, ParameterValue(int64_t{3}));
  EXPECT_EQ(io::parse_assignment("sonar.margin_m=0.05").value, ParameterValue(0.05));
  EXPECT_EQ(io::parse_assignment("sonar.enabled=false").value, ParameterValue(false));
  EXPECT_EQ(io::parse_assignment("reprojection.mode=paper").value, ParameterValue(std::string("paper")));
  EXPECT_THROW(io::parse_assignment("no_equals"), ParameterError);
}

}  // namespace
}  // namespace glassfuse::test
