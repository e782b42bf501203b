// Scenario files (io/scenario_file.hpp): geometry the renderer would draw otherwise than written
// (an opening outside its wall, stacked openings, a rotated box, a sticker off its pane, a
// negative size) is refused with its line, never silently redrawn.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "glassfuse/io/scenario_file.hpp"

namespace glassfuse {
namespace {

namespace fs = std::filesystem;

// A one-frame scenario whose objects are `objects` (YAML list items at two spaces).
std::string scenario_file(const std::string& name, const std::string& objects) {
  const fs::path path = fs::path(::testing::TempDir()) / ("glassfuse_scenario_" + name + "_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path) << "name: x\nseed: 1\nframes: 1\ntrajectory:\n  keyframes:\n    - {t: 0.0, position: [0, 0, 0]}\n"
                         "objects:\n" << objects;
  return path.string();
}

// The error `objects` gets, or "" if the file loads.
std::string refusal(const std::string& name, const std::string& objects) {
  try {
    io::load_scenario(scenario_file(name, objects));
  } catch (const io::ScenarioError& e) {
    return e.what();
  }
  return "";
}

const std::string kWall = "  - type: wall\n    centre: [0, 0, 2]\n    size: [3, 2]\n    openings:\n";

TEST(ScenarioFile, GeometryAsWrittenLoads) {
  // Openings touching edge to edge and flush with the wall's border are fine.
  EXPECT_EQ(refusal("touching", kWall + "      - {offset: [-1, 0], size: [1, 2]}\n      - {offset: [0, 0], size: [1, 2]}\n"
                                        "      - {offset: [1, 0.5], size: [1, 1]}\n"),
            "");
  EXPECT_EQ(refusal("good", kWall + "      - {offset: [-0.8, 0], size: [1, 1]}\n      - {offset: [0.6, 0.2], size: [1, 1.5],"
                                    " stickers: [{centre: [0.3, 0.5], size: [0.2, 0.2]}]}\n"
                                    "  - {type: box, centre: [0, 0.5, 3], size: [1, 1, 1]}\n"
                                    "  - {type: pane, centre: [0, 0, 2], size: [0.2, 0.2], frame: 0.2}\n"),
            "");
}

TEST(ScenarioFile, ImpossibleGeometryIsRefusedWithItsLine) {
  const auto expect_refused = [](const std::string& name, const std::string& objects, const std::string& reason,
                                 const std::string& line) {
    const std::string why = refusal(name, objects);
    EXPECT_NE(why.find(reason), std::string::npos) << name << ": " << why;
    EXPECT_NE(why.find(".yaml:" + line + ":"), std::string::npos) << name << ": " << why;
  };
  expect_refused("outside", kWall + "      - {offset: [1.2, 0], size: [1, 1]}\n", "an opening must lie inside its wall", "12");
  expect_refused("stacked", kWall + "      - {offset: [0, -0.5], size: [1, 0.8]}\n      - {offset: [0.3, 0.5], size: [1, 0.8]}\n",
                 "must not overlap in x", "13");
  expect_refused("thick_frame", kWall + "      - {offset: [0, 0], size: [1, 1], frame: 0.5}\n",
                 "frame must be narrower than half the opening", "12");
  expect_refused("default_frame", kWall + "      - {offset: [0, 0], size: [0.08, 1]}\n",
                 "the default frame (0.05 m) must be narrower than half the opening", "12");
  expect_refused("wall_frame", "  - {type: wall, centre: [0, 0, 2], size: [3, 2], frame: 0.1}\n", "set frame in each opening", "8");
  expect_refused("glass_wall", "  - {type: wall, centre: [0, 0, 2], size: [3, 2], material: glass}\n", "a wall is opaque", "8");
  expect_refused("pane_openings", "  - type: pane\n    centre: [0, 0, 2]\n    size: [1, 1]\n    openings:\n"
                                  "      - {offset: [0, 0], size: [0.5, 0.5]}\n", "openings are for walls only", "12");
  expect_refused("negative", "  - {type: rectangle, centre: [0, 0, 2], size: [-1, 1]}\n", "size must be > 0", "8");
  // A typo names the keys that would have been read.
  expect_refused("typo", "  - {type: rectangle, centre: [0, 0, 2], sise: [1, 1]}\n",
                 "unknown key 'sise' in an object (known: ", "8");
  expect_refused("flat_box", "  - {type: box, centre: [0, 0, 2], size: [1, 0, 1]}\n", "a box's size must be > 0", "8");
  expect_refused("box_pitch", "  - {type: box, centre: [0, 0, 2], size: [1, 1, 1], pitch_deg: 30}\n",
                 "a box is axis-aligned, without frame or stickers: no pitch_deg", "8");
  expect_refused("sticker_off", "  - {type: pane, centre: [0, 0, 2], size: [1, 1], stickers: [{centre: [5, 5], size: [0.1, 0.1]}]}\n",
                 "a sticker must lie on its pane", "8");
  expect_refused("sticker_opaque", "  - {type: rectangle, centre: [0, 0, 2], size: [1, 1], stickers: [{centre: [0, 0], size: [0.1, 0.1]}]}\n",
                 "stickers are for glass only", "8");
  expect_refused("hole_sticker", kWall + "      - {offset: [0, 0], size: [1, 1], glass: false, stickers: [{centre: [0, 0], size: [0.1, 0.1]}]}\n",
                 "an opening without glass", "12");
}

// simulate accepted a NaN object centre and wrote a scene.yaml that `map` then refused.
TEST(ScenarioFile, NanAndInfinityAreRefusedWithTheirLine) {
  for (const char* bad : {".nan", ".NaN", ".inf", "-.inf"}) {
    const std::string why = refusal("nan", std::string("  - {type: box, centre: [0, ") + bad + ", 3], size: [1, 1, 1]}\n");
    EXPECT_NE(why.find("'centre' must hold finite numbers"), std::string::npos) << bad << ": " << why;
    EXPECT_NE(why.find(".yaml:8:"), std::string::npos) << bad << ": " << why;
  }
  const std::string scalar = refusal("nan_frame", "  - {type: pane, centre: [0, 0, 2], size: [1, 1], frame: .nan}\n");
  EXPECT_NE(scalar.find("'frame' must be a finite number"), std::string::npos) << scalar;
}

}  // namespace
}  // namespace glassfuse
