// End-to-end regression on short simulated flights: simulate -> process -> evaluate, with the
// numbers the suite reproduces (docs/results.md) as floors. Also the simulator's determinism.
#include <gtest/gtest.h>

#include <filesystem>

#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/sim/simulator.hpp"
#include "glassfuse/sonar_history.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/offline.hpp"

namespace glassfuse {
namespace {

namespace fs = std::filesystem;

std::string scenario_path(const std::string& name) {
  return std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios/" + name;
}

tools::Scores simulate_and_score(const std::string& scenario_file, int frames, const std::string& preset) {
  sim::Scenario scenario = io::load_scenario(scenario_path(scenario_file));
  scenario.frames = frames;
  const fs::path dir = fs::path(::testing::TempDir()) / ("glassfuse_regression_" + scenario.name + "_" + preset);
  fs::remove_all(dir);
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  const io::Dataset dataset = io::Dataset::open((dir / "dataset").string());
  tools::process_dataset(dataset, (dir / "result").string(), make_preset(preset));
  return tools::evaluate(dataset, (dir / "result").string());
}

TEST(OfflineRegression, HeadOnClearPaneIsFoundAndFilled) {
  // 40 frames: from 3.2 m to about 1.7 m from the pane. With the physical speckle
  // (docs/simulator.md) the speckle is 10-14 px beyond 2.4 m, where the paper's fixed 21 px kernel
  // does not find it (issue 9): those frames score 0, hence the lower mIoU floor (measured 0.49).
  const tools::Scores s = simulate_and_score("head_on_clear.yaml", 40, "preset1");
  EXPECT_GE(s.miou, 0.45);
  EXPECT_GE(s.precision, 0.85); // suite: 0.910
  EXPECT_GE(s.recall, 0.6);     // suite: 0.926
  EXPECT_LT(s.depth_median_error_m, 0.01);
}

// Issue 9's floor: on a head-on sweep whose speckle shrinks as 1/d (26 px at 1 m, 8.7 px at 3 m,
// docs/simulator.md), the sonar-sized bank finds the pane at 1.2 m and at 3 m, where the paper's
// fixed 21 px kernel finds next to nothing. If the scale handling is lost, this fails.
TEST(OfflineRegression, ScaleAwareKernelsFindTheSpeckleWhereTheFixedKernelCannot) {
  sim::Scenario scenario = io::load_scenario(scenario_path("sweep_head_on_exp100.yaml"));
  const fs::path dir = fs::path(::testing::TempDir()) / "glassfuse_regression_scale_sweep";
  fs::remove_all(dir);
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  const io::Dataset dataset = io::Dataset::open((dir / "dataset").string());
  auto recall_at = [&](const char* mode, double near_m, double far_m) {
    PipelineParameters params = make_preset("preset1");
    EXPECT_TRUE(parse_scale_mode(mode, params.speckle.scale_mode)) << mode;
    const std::string result = (dir / mode).string();
    tools::process_dataset(dataset, result, params);
    const auto binned = tools::evaluate_binned(dataset, result, tools::BinAxis::kDistance, 0.5);
    std::pair<double, double> recall{-1, -1};
    for (const auto& bin : binned.bins) {
      if (near_m >= bin.low && near_m < bin.high) recall.first = bin.scores.recall;
      if (far_m >= bin.low && far_m < bin.high) recall.second = bin.scores.recall;
    }
    return recall;
  };
  const auto sonar = recall_at("sonar", 1.2, 2.9), multi = recall_at("multi", 1.2, 2.9);
  const auto fixed = recall_at("fixed", 1.2, 2.9);
  EXPECT_GE(sonar.first, 0.8);
  EXPECT_GE(sonar.second, 0.8);
  EXPECT_GE(multi.first, 0.8);
  EXPECT_GE(multi.second, 0.8);
  EXPECT_LT(fixed.second, 0.5);  // the sweep does test the scale: 8-10 px is below what 21 px can score
}

TEST(OfflineRegression, RoomWithoutGlassHasNoFalsePositiveFrame) {
  const tools::Scores s = simulate_and_score("no_glass_room.yaml", 30, "preset3");
  EXPECT_EQ(s.no_glass_frames, 30);
  EXPECT_EQ(s.false_positive_frames, 0);
}

TEST(OfflineRegression, PaneWithClutterBehindIsFoundWithTheSonarFilter) {
  // The paper's "w/o sonar" rows: clutter behind the pane fills the empty space around the speckle.
  const tools::Scores with_sonar = simulate_and_score("head_on_background.yaml", 40, "preset3");
  EXPECT_GE(with_sonar.recall, 0.6);
  EXPECT_GE(with_sonar.precision, 0.85);
}

TEST(Simulator, SameSeedSameFramesOtherSeedOtherNoise) {
  sim::Scenario scenario = io::load_scenario(scenario_path("head_on_clear.yaml"));
  scenario.jitter = sim::Jitter{};  // the trajectory jitter follows the seed too; keep the poses fixed
  const sim::Simulator a(scenario), b(scenario);
  const sim::SimulatedFrame fa = a.render(25), fb = b.render(25);
  EXPECT_EQ(cv::countNonZero(fa.depth_mm != fb.depth_mm), 0);
  EXPECT_EQ(cv::countNonZero(fa.gt_mask != fb.gt_mask), 0);
  const auto sa = a.sonar(), sb = b.sonar();
  ASSERT_EQ(sa.size(), sb.size());
  for (size_t i = 0; i < sa.size(); ++i) EXPECT_DOUBLE_EQ(sa[i].range_m, sb[i].range_m);
  scenario.seed += 1;
  const sim::SimulatedFrame fc = sim::Simulator(scenario).render(25);
  EXPECT_GT(cv::countNonZero(fa.depth_mm != fc.depth_mm), 1000) << "noise follows the seed";
  EXPECT_EQ(cv::countNonZero(fa.gt_mask != fc.gt_mask), 0) << "the ground truth does not";
}

TEST(Simulator, SpeckleIsDrawnOnlyWithinItsRange) {
  sim::Scenario scenario = io::load_scenario(scenario_path("head_on_clear.yaml"));
  scenario.speckle.max_range_m = 3.0;
  const sim::Simulator simulator(scenario);
  EXPECT_EQ(simulator.render(0).speckles, 0) << "3.2 m: beyond the speckle's 3.0 m range";
  EXPECT_EQ(simulator.render(30).speckles, 1);
  EXPECT_EQ(simulator.render(55).speckles, 1);
}

TEST(SonarHistory, NewestReadingAtOrBeforeTheFrameEvenWhenReadingsArriveOutOfOrder) {
  SonarHistory history(3);
  auto reading = [](double range, int64_t stamp) {
    SonarReading r;
    r.range_m = range;
    r.stamp_ns = stamp;
    return r;
  };
  EXPECT_FALSE(history.at_or_before(100).has_value());
  history.push(reading(1.0, 100));
  history.push(reading(3.0, 300));
  history.push(reading(2.0, 200));  // late
  ASSERT_TRUE(history.at_or_before(250).has_value());
  EXPECT_DOUBLE_EQ(history.at_or_before(250)->range_m, 2.0);
  EXPECT_DOUBLE_EQ(history.at_or_before(300)->range_m, 3.0);
  EXPECT_FALSE(history.at_or_before(99).has_value()) << "never a reading from the future";
  history.push(reading(4.0, 400));  // capacity 3: the oldest (100) falls out
  EXPECT_FALSE(history.at_or_before(150).has_value());
  EXPECT_DOUBLE_EQ(history.newest()->range_m, 4.0);
}

}  // namespace
}  // namespace glassfuse
