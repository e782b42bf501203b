// Issue 25 end to end: the physical sensor model's close approach, simulated, processed and scored,
// from depth alone and with the amplitude image the simulator writes beside it.
#include <gtest/gtest.h>

#include <filesystem>

#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/offline.hpp"

namespace glassfuse {
namespace {

namespace fs = std::filesystem;

struct Approach {
  io::Dataset dataset;
  fs::path dir;
};

Approach simulate(const std::string& name, const std::string& sensor_yaml) {
  sim::Scenario scenario = io::load_scenario(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/" + name);
  if (!sensor_yaml.empty()) io::read_sensor_model("test", YAML::Load(sensor_yaml), scenario.sensor);
  const fs::path dir = fs::path(::testing::TempDir()) / ("glassfuse_close_" + scenario.name + "_" + std::to_string(sensor_yaml.size()));
  fs::remove_all(dir);
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  return {io::Dataset::open((dir / "dataset").string()), dir};
}

tools::BinnedScores score(const Approach& a, bool amplitude, const std::string& tag) {
  PipelineParameters params = make_preset("preset1");
  params.cores.use_amplitude = amplitude;
  const std::string result = (a.dir / tag).string();
  tools::process_dataset(a.dataset, result, params);
  return tools::evaluate_binned(a.dataset, result, tools::BinAxis::kDistance, 0.5);
}

TEST(CloseRange, ThinRingsAreFoundInEveryBinFromHalfAMetreWithAndWithoutAmplitude) {
  // A driver that trusts only pixels above 10 % of the full well: close in the valid ring is a thin
  // band around the saturated core (docs/simulator.md). The target of issue 25: recall >= 0.85 in
  // every 0.5 m bin from 0.5 to 3.5 m at precision >= 0.95.
  const Approach a = simulate("close_head_on_physical.yaml", "{min_amplitude: 0.1}");
  ASSERT_FALSE(a.dataset.frames().empty());
  for (const bool amplitude : {false, true}) {
    const tools::BinnedScores binned = score(a, amplitude, amplitude ? "with" : "without");
    for (const auto& bin : binned.bins) {
      if (bin.low < 0.5 - 1e-9 || bin.high > 3.5 + 1e-9 || bin.frames.empty()) continue;
      EXPECT_GE(bin.scores.recall, 0.85) << "bin " << bin.low << "-" << bin.high << " amplitude " << amplitude;
      EXPECT_GE(bin.scores.precision, 0.95) << "bin " << bin.low << "-" << bin.high << " amplitude " << amplitude;
    }
  }
}

TEST(CloseRange, TheAmplitudePathAndTheDepthPathAgreeOnACleanApproach) {
  const Approach a = simulate("close_head_on_physical.yaml", "");
  const tools::BinnedScores depth = score(a, false, "depth"), amplitude = score(a, true, "amplitude");
  ASSERT_EQ(depth.bins.size(), amplitude.bins.size());
  for (size_t b = 0; b < depth.bins.size(); ++b) {
    EXPECT_NEAR(depth.bins[b].scores.recall, amplitude.bins[b].scores.recall, 0.01) << "bin " << depth.bins[b].low;
    EXPECT_NEAR(depth.bins[b].scores.precision, amplitude.bins[b].scores.precision, 0.01) << "bin " << depth.bins[b].low;
    EXPECT_NEAR(depth.bins[b].scores.miou, amplitude.bins[b].scores.miou, 0.01) << "bin " << depth.bins[b].low;
  }
}

}  // namespace
}  // namespace glassfuse
