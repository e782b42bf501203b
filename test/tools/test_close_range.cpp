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

tools::BinnedScores score(const Approach& a, bool amplitude, const std::string& tag, bool cores = true,
                          ScaleMode mode = ScaleMode::kSonar) {
  PipelineParameters params = make_preset("preset3");
  params.speckle.scale_mode = mode;
  params.cores.use_amplitude = amplitude;
  params.cores.enabled = cores;
  const std::string result = (a.dir / tag).string();
  tools::process_dataset(a.dataset, result, params);
  return tools::evaluate_binned(a.dataset, result, tools::BinAxis::kDistance, 0.5);
}

TEST(CloseRange, BloomedSpecklesAreFoundInEveryBinFromHalfAMetreWithAndWithoutAmplitude) {
  // A long exposure through a hazy lens (docs/simulator.md): the halo grows to 2-3 times the radius
  // law, with a saturated core. Issue 25's target: recall >= 0.85 in every 0.5 m bin from 0.5 to
  // 3.5 m at precision >= 0.95, from depth alone and with amplitude; without the core stage the
  // halo fits no kernel and fails the size check (the control).
  const Approach a = simulate("close_head_on_physical.yaml", "{white_saturation_range_m: 0.6, scatter_fraction: 0.15}");
  ASSERT_FALSE(a.dataset.frames().empty());
  auto in_range = [](const tools::BinScores& bin) { return bin.low >= 0.5 - 1e-9 && bin.high <= 3.5 + 1e-9 && !bin.frames.empty(); };
  for (const bool amplitude : {false, true}) {
    const tools::BinnedScores binned = score(a, amplitude, amplitude ? "with" : "without");
    for (const auto& bin : binned.bins) {
      if (!in_range(bin)) continue;
      EXPECT_GE(bin.scores.recall, 0.85) << "bin " << bin.low << "-" << bin.high << " amplitude " << amplitude;
      EXPECT_GE(bin.scores.precision, 0.95) << "bin " << bin.low << "-" << bin.high << " amplitude " << amplitude;
    }
  }
  const tools::BinnedScores control = score(a, false, "no_cores", false);
  int missed = 0, bins = 0;
  for (const auto& bin : control.bins) {
    if (!in_range(bin)) continue;
    ++bins;
    missed += bin.scores.recall < 0.5 ? 1 : 0;
  }
  EXPECT_GT(bins, 4);
  EXPECT_EQ(missed, bins);
}

TEST(CloseRange, TheAmplitudePathAndTheDepthPathAgreeOnACleanApproach) {
  const Approach a = simulate("close_head_on_physical.yaml", "");
  const tools::BinnedScores depth = score(a, false, "depth"), amplitude = score(a, true, "amplitude");
  ASSERT_EQ(depth.bins.size(), amplitude.bins.size());
  // From 0.5 m out (below, the saturated core is most of the spot and the amplitude path finds
  // 4 points more of it: 99.4 against 95.2 % at 0.3-0.5 m, measured 2026-12-24).
  for (size_t b = 0; b < depth.bins.size(); ++b) {
    if (depth.bins[b].low < 0.5 - 1e-9) continue;
    EXPECT_NEAR(depth.bins[b].scores.recall, amplitude.bins[b].scores.recall, 0.01) << "bin " << depth.bins[b].low;
    EXPECT_NEAR(depth.bins[b].scores.precision, amplitude.bins[b].scores.precision, 0.01) << "bin " << depth.bins[b].low;
    EXPECT_NEAR(depth.bins[b].scores.miou, amplitude.bins[b].scores.miou, 0.01) << "bin " << depth.bins[b].low;
  }
}

TEST(CloseRange, TheTenDegreePaneKeepsItsPrecisionInFixedModeFromDepthAlone) {
  // Fixed mode's one kernel (r_B 21) pairs beside the saturated core of the pane's speckle and
  // measured the core's halo again, 8 cm nearer: a second detection of one speckle, whose plane
  // cut a region that leaked into the open air, and the pane map kept that outline (precision
  // 27-64 % past 1.5 m, measured 2026-12-25). One pane has one specular spot: a blob centred within
  // another's radius is that speckle again.
  const Approach a = simulate("close_angled_10_physical.yaml", "");
  const tools::BinnedScores binned = score(a, false, "fixed", true, ScaleMode::kFixed);
  int bins = 0;
  for (const auto& bin : binned.bins) {
    if (bin.low < 0.5 - 1e-9 || bin.high > 3.5 + 1e-9 || bin.frames.empty()) continue;
    ++bins;
    EXPECT_GE(bin.scores.recall, 0.85) << "bin " << bin.low << "-" << bin.high;
    EXPECT_GE(bin.scores.precision, 0.95) << "bin " << bin.low << "-" << bin.high;
  }
  EXPECT_GE(bins, 6);
}

}  // namespace
}  // namespace glassfuse
