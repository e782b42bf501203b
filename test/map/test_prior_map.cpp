// A prior map (map.prior_file, docs/map.md "A prior map"): the map of an earlier flight, saved in
// the format `record` and `process` write, read back and loaded before the first frame. Its panes
// are drawn in frames that never show their speckle, merge with new observations, are dropped when
// the depth contradicts them, are cleared by map.reset; bad files are refused with their reason.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "glassfuse/io/map_file.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/map/map_stage.hpp"
#include "glassfuse/pipeline.hpp"
#include "glassfuse/sim/simulator.hpp"
#include "glassfuse/sonar_history.hpp"
#include "glassfuse/tools/evaluation.hpp"
#include "glassfuse/tools/offline.hpp"
#include "map/side_view_flight.hpp"

namespace glassfuse {
namespace {

namespace fs = std::filesystem;
using namespace map_test;

fs::path temp(const std::string& name) { return fs::path(::testing::TempDir()) / ("glassfuse_prior_" + name); }

int speckles_of(const Flight& flight) { return count_source(*flight.speckle, DetectionSource::kSpeckle); }

tools::FrameScore score(const PipelineResult& r, const cv::Mat& truth) { return tools::score_frame(r.mask, truth); }

// The map of an earlier flight over the head-on frames, saved and read back as a file.
std::string earlier_flight_map(const std::string& name) {
  const sim::Simulator simulator(scenario_with("", "plain"));
  Flight earlier(make_preset("preset3"));
  for (int i = 0; i < kSideFrom; ++i) earlier.run(simulator, i);
  EXPECT_EQ(earlier.map.map().confirmed_count(), 1u);
  const std::string path = temp(name + "_map.yaml").string();
  io::write_map_file(path, io::map_file_of(earlier.map.map(), 0));
  return path;
}

TEST(PriorMap, PriorPaneIsFilledInFramesThatNeverShowItsSpeckle) {
  const std::string file = earlier_flight_map("fill");
  const sim::Simulator simulator(scenario_with("", "plain"));
  Flight scratch(make_preset("preset3"));
  Flight with_prior(make_preset("preset3"));
  ASSERT_EQ(with_prior.map.load_prior(io::prior_panes(io::read_map_file(file))), 1u);
  // Only the side view: this flight never sees the pane head-on.
  for (int i = kSideFrom; i < 30; ++i) {
    const PipelineResult& plain = scratch.run(simulator, i);
    EXPECT_EQ(cv::countNonZero(plain.mask), 0) << "frame " << i << ": from scratch nothing can be filled";
    const PipelineResult& r = with_prior.run(simulator, i);
    ASSERT_EQ(speckles_of(with_prior), 0) << "frame " << i;
    const tools::FrameScore s = score(r, with_prior.frame_truth.gt_mask);
    ASSERT_GT(s.tp + s.fn, 20000) << "frame " << i << ": the pane should be in view";
    EXPECT_GE(static_cast<double>(s.tp) / static_cast<double>(s.tp + s.fn), 0.85) << "frame " << i;
    EXPECT_GE(static_cast<double>(s.tp) / static_cast<double>(s.tp + s.fp), 0.95) << "frame " << i;
    ASSERT_FALSE(r.detections.empty());
    EXPECT_EQ(r.detections.back().source, DetectionSource::kMap);
  }
  EXPECT_EQ(with_prior.map.map().counters().prior_loaded, 1u);
  EXPECT_EQ(with_prior.map.map().counters().prior_dropped, 0u);
}

TEST(PriorMap, PriorPaneMergesWithNewObservations) {
  const std::string file = earlier_flight_map("merge");
  const sim::Simulator simulator(scenario_with("", "plain"));
  Flight flight(make_preset("preset3"));
  flight.map.load_prior(io::prior_panes(io::read_map_file(file)));
  const MapPane before = flight.map.map().panes().front();
  ASSERT_TRUE(before.prior);
  int speckles = 0;
  for (int i = 0; i < kSideFrom; ++i) {
    flight.run(simulator, i);
    speckles += speckles_of(flight);
  }
  ASSERT_GE(speckles, 5);
  // The same pane, seen again: merged into the prior pane, not a second one beside it.
  ASSERT_EQ(flight.map.map().panes().size(), 1u);
  const MapPane& after = flight.map.map().panes().front();
  EXPECT_EQ(after.id, before.id);
  EXPECT_GE(after.observations, before.observations + static_cast<uint32_t>(speckles) - 1);
  EXPECT_TRUE(after.confirmed);
  EXPECT_NEAR(std::abs(after.normal.dot(before.normal)), 1.0, 1e-3);  // the same plane, refined
  EXPECT_NEAR(after.area_m2(), before.area_m2(), 0.2 * before.area_m2());
  EXPECT_EQ(flight.map.map().counters().heard_past, 0u) << "the sonar hears a pane that is there at its distance";
}

TEST(PriorMap, PriorPaneTheDepthContradictsIsDropped) {
  const std::string file = earlier_flight_map("drop");
  // Since the earlier flight a board stands before the whole pane (a door closed before it, a
  // pane boarded up): returns well in front of where the pane should be.
  const sim::Simulator boarded(scenario_with(
      "  - {type: box, name: board, centre: [-0.3, 0.0, 1.4], size: [1.6, 1.6, 0.05]}\n", "board"));
  PipelineParameters params = make_preset("preset3");
  Flight flight(params);
  flight.map.load_prior(io::prior_panes(io::read_map_file(file)));
  int i = kSideFrom;
  for (; i < kSideFrom + params.map.drop_count - 1; ++i) {
    const PipelineResult& r = flight.run(boarded, i);
    const cv::Mat& depth = flight.frame_truth.depth_mm;
    const cv::Mat board = (depth > 0) & (depth < 1600);  // the board's returns, well before the pane
    ASSERT_GT(cv::countNonZero(board), 20000) << "frame " << i;
    EXPECT_EQ(cv::countNonZero(r.mask & board), 0) << "frame " << i << ": the board was painted over";
    EXPECT_EQ(flight.map.map().confirmed_count(), 1u) << "frame " << i << ": dropped too early";
  }
  flight.run(boarded, i++);
  EXPECT_EQ(flight.map.map().confirmed_count(), 0u);
  EXPECT_EQ(flight.map.map().counters().prior_dropped, 1u);
  // The board taken away again: the pane is gone from the map and not drawn any more.
  const sim::Simulator plain(scenario_with("", "plain"));
  EXPECT_EQ(cv::countNonZero(flight.run(plain, i).mask), 0);
}

// The pane taken out since the earlier flight, the opening left open with a wall 1.5 m behind it:
// the depth only shows returns behind where the pane was (what glass shows too), but the sonar,
// whose whole beam lies on the pane head-on, hears that wall instead of the pane.
std::string removed_pane_yaml() {
  std::string yaml = scenario_yaml("  - {type: rectangle, name: back, centre: [0, 0, 3.5], size: [4, 3]}\n");
  const std::string opening = "{offset: [0.0, 0.3], size: [1.2, 1.3]}";
  yaml.replace(yaml.find(opening), opening.size(), "{offset: [0.0, 0.3], size: [1.2, 1.3], glass: false}");
  return yaml;
}

std::string removed_pane_scenario(const std::string& name) {
  const fs::path path = temp(name + ".yaml");
  std::ofstream(path) << removed_pane_yaml();
  return path.string();
}

TEST(PriorMap, PriorPaneTheSonarHearsPastIsDropped) {
  const std::string file = earlier_flight_map("removed");
  const sim::Simulator removed(io::load_scenario(removed_pane_scenario("removed_scene")));
  PipelineParameters params = make_preset("preset3");
  Flight flight(params);
  flight.map.load_prior(io::prior_panes(io::read_map_file(file)));
  int filled_frames = 0, heard_frames = 0, i = 0;
  for (; i < kSideFrom && flight.map.map().confirmed_count() > 0; ++i) {
    const PipelineResult& r = flight.run(removed, i);
    EXPECT_EQ(cv::countNonZero(flight.frame_truth.gt_mask), 0);
    filled_frames += cv::countNonZero(r.mask) > 0 ? 1 : 0;
    heard_frames += flight.map.last_frame().panes_heard_past;
  }
  EXPECT_EQ(flight.map.map().confirmed_count(), 0u) << "the removed pane is still in the map";
  EXPECT_EQ(flight.map.map().counters().prior_dropped, 1u);
  EXPECT_GE(flight.map.map().counters().heard_past, static_cast<uint64_t>(params.map.drop_count));
  // Each frame the sonar hears past it, the pane is not drawn: no false glass while it is dropped.
  EXPECT_GE(heard_frames, params.map.drop_count);
  EXPECT_EQ(filled_frames, 0) << "a pane the sonar hears past was drawn";
  for (; i < kSideFrom; ++i) EXPECT_EQ(cv::countNonZero(flight.run(removed, i).mask), 0) << "frame " << i;
  // Without the sonar check the depth alone cannot tell the hole from glass: the pane stays.
  params.map.sonar_half_angle_deg = 0;
  Flight depth_only(params);
  depth_only.map.load_prior(io::prior_panes(io::read_map_file(file)));
  for (int j = 0; j < kSideFrom; ++j) depth_only.run(removed, j);
  EXPECT_EQ(depth_only.map.map().confirmed_count(), 1u);
}

// The side-view scene flown straight at the pane instead: 2.6 m away, closing at 1.6 m/s from
// t = 0.3 s to 1.3 s, then hovering 1 m before it. The pane shows no speckle (the spot's range set
// below the flight's), so only the map can draw it, and only the sonar judges it head-on.
sim::Scenario approach_scenario(std::string yaml, const std::string& name) {
  const std::string keyframes_from = "    - {t: 0.0", keyframes_to = "objects:";
  const size_t from = yaml.find(keyframes_from), to = yaml.find(keyframes_to);
  yaml.replace(from, to - from,
               "    - {t: 0.0, position: [0, 0, -0.6]}\n"
               "    - {t: 0.3, position: [0, 0, -0.6]}\n"
               "    - {t: 1.3, position: [0, 0, 1.0]}\n"
               "    - {t: 2.0, position: [0, 0, 1.0]}\n");
  yaml.replace(yaml.find("frames: 30"), 10, "frames: 20");
  return scenario_from_yaml(yaml + "speckle: {max_range_m: 0.05}\n", name);
}

// A reading 0.15 s old (a slow sonar driver, within sonar.max_age_s) while closing at 1.6 m/s was
// taken 0.24 m further back: beyond the pane by more than the check's slack at these distances.
// Moved to the frame's stamp by the camera's velocity, it is the pane's echo, and the pane stays.
TEST(PriorMap, PriorPaneStaysWhileClosingOnItWithAnOldSonarReading) {
  const std::string file = earlier_flight_map("approach");
  const sim::Simulator approach(approach_scenario(scenario_yaml(""), "approach"));
  PipelineParameters params = make_preset("preset3");
  Flight flight(params);
  flight.sonar_delay_ns = 150'000'000;
  ASSERT_EQ(flight.map.load_prior(io::prior_panes(io::read_map_file(file))), 1u);
  int overshooting = 0;
  for (int i = 0; i < 20; ++i) {
    const PipelineResult& r = flight.run(approach, i);
    ASSERT_EQ(speckles_of(flight), 0) << "frame " << i;
    if (i < 2) continue;  // no reading is 0.15 s old yet: the pane is drawn, nothing judges it
    ASSERT_EQ(r.sonar, SonarStatus::kUsed) << "frame " << i;
    EXPECT_GE(r.sonar_age_s, 0.15) << "frame " << i;
    const double distance = 2.0 - approach.odometry()[static_cast<size_t>(i)].position.z();
    if (WallOpeningFinder::echo_beyond(r.sonar_range_m, distance, params.map.depth_margin_m)) ++overshooting;
    EXPECT_EQ(flight.map.last_frame().panes_heard_past, 0) << "frame " << i << ", " << distance << " m away";
    const tools::FrameScore s = score(r, flight.frame_truth.gt_mask);
    ASSERT_GT(s.tp + s.fn, 20000) << "frame " << i;
    EXPECT_GE(static_cast<double>(s.tp) / static_cast<double>(s.tp + s.fn), 0.85) << "frame " << i;
  }
  // The old readings alone would have heard past the pane in these frames: enough to drop it.
  EXPECT_GE(overshooting, params.map.drop_count);
  EXPECT_EQ(flight.map.map().confirmed_count(), 1u);
  EXPECT_EQ(flight.map.map().counters().heard_past, 0u);
}

// The same approach with the same old readings where the pane was taken out: moved to the frame's
// stamp, the echo still comes from the wall 1.5 m behind, and the pane is dropped without being drawn.
TEST(PriorMap, OldSonarReadingsWhileClosingStillDropARemovedPane) {
  const std::string file = earlier_flight_map("approach_removed");
  const sim::Simulator removed(approach_scenario(removed_pane_yaml(), "approach_removed"));
  PipelineParameters params = make_preset("preset3");
  Flight flight(params);
  flight.sonar_delay_ns = 150'000'000;
  flight.map.load_prior(io::prior_panes(io::read_map_file(file)));
  int filled_frames = 0;
  for (int i = 0; i < 20; ++i) {
    const PipelineResult& r = flight.run(removed, i);
    if (i < 2) continue;  // no reading is 0.15 s old yet: the pane is drawn, nothing judges it
    ASSERT_EQ(r.sonar, SonarStatus::kUsed) << "frame " << i;
    filled_frames += cv::countNonZero(r.mask) > 0 ? 1 : 0;
  }
  EXPECT_EQ(flight.map.map().confirmed_count(), 0u) << "the removed pane is still in the map";
  EXPECT_EQ(filled_frames, 0) << "a pane the sonar hears past was drawn";
}

TEST(PriorMap, ResetClearsThePriorPanesToo) {
  const std::string file = earlier_flight_map("reset");
  PipelineParameters params = make_preset("preset3");
  MapStage stage(params.map);
  ASSERT_EQ(stage.load_prior(io::prior_panes(io::read_map_file(file))), 1u);
  params.map.reset = true;
  stage.set_parameters(params.map);
  EXPECT_TRUE(stage.map().panes().empty());
}

TEST(PriorMap, ProcessStartsFromThePriorAndSavesItsMap) {
  const fs::path dir = temp("process");
  fs::remove_all(dir);
  sim::Scenario scenario = scenario_with("", "plain");
  tools::simulate_to_dataset(scenario, (dir / "dataset").string());
  const io::Dataset dataset = io::Dataset::open((dir / "dataset").string());
  PipelineParameters params = make_preset("preset3");
  const tools::ProcessSummary first = tools::process_dataset(dataset, (dir / "first").string(), params);
  EXPECT_EQ(first.prior_panes_loaded, 0u);
  ASSERT_TRUE(fs::exists(dir / "first" / "map.yaml"));
  const io::MapFile saved = io::read_map_file((dir / "first" / "map.yaml").string());
  ASSERT_EQ(saved.panes.size(), 1u);
  EXPECT_TRUE(saved.panes[0].confirmed);
  params.map.prior_file = (dir / "first" / "map.yaml").string();
  const tools::ProcessSummary second = tools::process_dataset(dataset, (dir / "second").string(), params);
  EXPECT_EQ(second.prior_panes_loaded, 1u);
  EXPECT_EQ(second.panes_confirmed, 1u);
  // With the prior, frame 0 (before any speckle was confirmed) is filled too.
  EXPECT_GE(tools::evaluate(dataset, (dir / "second").string()).recall,
            tools::evaluate(dataset, (dir / "first").string()).recall);
  // A bad prior: refused before the result folder exists.
  params.map.prior_file = (dir / "missing.yaml").string();
  EXPECT_THROW(tools::process_dataset(dataset, (dir / "third").string(), params), io::DatasetError);
  EXPECT_FALSE(fs::exists(dir / "third"));
}

// A valid one-pane file: a 1 x 1 m pane in the plane z = 2, facing the camera at the origin.
std::string good_map(const std::string& replace_from = "", const std::string& replace_with = "") {
  std::string text = R"(format: glassfuse-map
version: 1
frame_id: world
stamp_ns: 5
revision: 3
panes:
  - id: 4
    confirmed: true
    observations: 7
    confidence: 1
    first_seen_ns: 1
    last_seen_ns: 2
    normal: [0, 0, 1]
    offset: 2
    polygon:
      - [-0.5, -0.5, 2]
      - [0.5, -0.5, 2]
      - [0.5, 0.5, 2]
      - [-0.5, 0.5, 2]
)";
  if (!replace_from.empty()) {
    const auto at = text.find(replace_from);
    EXPECT_NE(at, std::string::npos) << replace_from;
    text.replace(at, replace_from.size(), replace_with);
  }
  return text;
}

std::string refusal(const std::string& text, const std::string& name) {
  const std::string path = temp(name + ".yaml").string();
  std::ofstream(path) << text;
  try {
    io::read_map_file(path);
  } catch (const io::DatasetError& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(PriorMapFile, RoundTripsAndKeepsOnlyConfirmedPanes) {
  const std::string path = temp("good.yaml").string();
  // A second, tentative pane after the confirmed one.
  std::ofstream(path) << good_map() << R"(  - id: 9
    confirmed: false
    observations: 1
    confidence: 1
    first_seen_ns: 1
    last_seen_ns: 1
    normal: [1, 0, 0]
    offset: 3
    polygon: [[3, 0, 0], [3, 1, 0], [3, 1, 1]]
)";
  const io::MapFile map = io::read_map_file(path);
  ASSERT_EQ(map.panes.size(), 2u);
  EXPECT_EQ(map.stamp_ns, 5);
  EXPECT_EQ(map.revision, 3u);
  const auto prior = io::prior_panes(map);
  ASSERT_EQ(prior.size(), 1u);  // the tentative pane 9 is left out
  EXPECT_EQ(prior[0].id, 4u);
  EXPECT_EQ(prior[0].observations, 7u);
  PaneMap pane_map;
  ASSERT_EQ(pane_map.load_prior(prior), 1u);
  const MapPane& p = pane_map.panes().front();
  EXPECT_TRUE(p.confirmed);
  EXPECT_NEAR(p.area_m2(), 1.0, 1e-6);
  EXPECT_NEAR(p.offset, 2.0, 1e-9);
  // Written back, read again: the same pane.
  io::write_map_file(path, io::map_file_of(pane_map, 5));
  const io::MapFile again = io::read_map_file(path);
  ASSERT_EQ(again.panes.size(), 1u);
  EXPECT_EQ(again.panes[0].id, 4u);
  EXPECT_EQ(again.panes[0].observations, 7u);
  EXPECT_EQ(again.panes[0].polygon.size(), 4u);
  // A new pane gets an id above the prior's (the tentative pane 9 was not loaded).
  PaneObservation o;
  o.normal = Eigen::Vector3d::UnitX();
  o.offset = 3;
  o.outline = {{3, 0, 0}, {3, 1, 0}, {3, 1, 1}};
  EXPECT_EQ(pane_map.integrate(o), 5u);
}

TEST(PriorMapFile, BadFilesAreRefusedWithTheirReason) {
  EXPECT_EQ(refusal(good_map(), "ok"), "(accepted)");
  const struct {
    const char* name;
    std::string text;
    const char* says;
  } cases[] = {
      {"not_yaml", "panes: [\n  - {", "not valid YAML"},
      {"format", good_map("glassfuse-map", "glassfuse-scene"), "not a glassfuse-map version 1 file"},
      {"version", good_map("version: 1", "version: 2"), "not a glassfuse-map version 1 file"},
      {"frame", good_map("frame_id: world", "frame_id: odom"), "frame_id 'odom' is not 'world'"},
      {"nan", good_map("normal: [0, 0, 1]", "normal: [0, .nan, 1]"), "non-finite"},
      {"inf", good_map("offset: 2", "offset: .inf"), "non-finite"},
      {"vertex_nan", good_map("[0.5, 0.5, 2]", "[0.5, .nan, 2]"), "non-finite"},
      {"not_unit", good_map("normal: [0, 0, 1]", "normal: [0, 0, 2]"), "not a unit vector"},
      // In-plane (a, b) coordinates or another offset sign: vertices off the plane.
      {"convention", good_map("offset: 2", "offset: -2"), "off the plane"},
      {"two_vertices", good_map("      - [0.5, 0.5, 2]\n      - [-0.5, 0.5, 2]\n", ""), "fewer than 3 vertices"},
      {"collinear", good_map("[0.5, 0.5, 2]\n      - [-0.5, 0.5, 2]", "[0.0, -0.5, 2]\n      - [0.2, -0.5, 2]"),
       "no area"},
      {"id_zero", good_map("id: 4", "id: 0"), "zero or not unique"},
      {"missing_key", good_map("    offset: 2\n", ""), "bad pane"},
      {"no_panes", "format: glassfuse-map\nversion: 1\nframe_id: world\n", "missing list 'panes'"},
      {"alias_bomb", "format: glassfuse-map\nversion: 1\nframe_id: world\na: &a [1]\nb: *a\npanes: []\n", "alias"},
  };
  for (const auto& c : cases) {
    const std::string said = refusal(c.text, c.name);
    EXPECT_NE(said.find(c.says), std::string::npos) << c.name << ": " << said;
    EXPECT_NE(said.find(temp(std::string(c.name) + ".yaml").string()), std::string::npos) << c.name << ": names the file";
  }
  const std::string missing = temp("does_not_exist.yaml").string();
  try {
    io::read_map_file(missing);
    ADD_FAILURE() << "a missing file was accepted";
  } catch (const io::DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("does_not_exist.yaml: no such file"), std::string::npos) << e.what();
  }
  try {
    io::read_map_file(::testing::TempDir());
    ADD_FAILURE() << "a folder was accepted";
  } catch (const io::DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace glassfuse
