// Bounded and confined inputs: YAML limits, dataset.yaml values, frames.csv paths and indices, PNG
// headers checked before decoding. Each case was accepted (or hung, or grew without bound) before.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "glassfuse/io/dataset.hpp"
#include "io/fresh_folder.hpp"
#include "glassfuse/io/parameter_file.hpp"
#include "glassfuse/io/scenario_file.hpp"
#include "glassfuse/io/yaml_limits.hpp"

namespace glassfuse::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) { return test::fresh_folder("limits_" + name); }

std::string yaml_refusal(const std::string& text) {
  try {
    load_yaml_text(text);
  } catch (const YAML::Exception& e) {
    return e.what();
  }
  return "";
}

// The 927-byte bomb of the issue, shortened: nine levels of nine aliases = 387M nodes if expanded.
std::string alias_bomb() {
  std::string text = "a: &a [x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'j'; ++c) {
    const char prev = static_cast<char>(c - 1);
    text += std::string(1, c) + ": &" + c + " [";
    for (int i = 0; i < 9; ++i) text += std::string(i ? ", " : "") + "*" + prev;
    text += "]\n";
  }
  return text;
}

TEST(YamlLimits, AliasBombIsRefusedBeforeExpansion) {
  const std::string why = yaml_refusal(alias_bomb());
  EXPECT_NE(why.find("aliases"), std::string::npos) << why;
}

TEST(YamlLimits, ParameterFileWithAnAliasBombIsRefusedWithTheLine) {
  const fs::path dir = fresh_dir("bomb");
  std::ofstream(dir / "p.yaml") << "glassfuse:\n  ros__parameters:\n    x: 1\n" << alias_bomb();
  try {
    read_parameter_file((dir / "p.yaml").string());
    FAIL() << "accepted";
  } catch (const ParameterFileError& e) {
    EXPECT_NE(std::string(e.what()).find("p.yaml:5"), std::string::npos) << e.what();
  }
}

TEST(YamlLimits, DuplicateKeysAreRefusedNotSilentlyReplaced) {
  const std::string why = yaml_refusal("speckle:\n  r_in: 10\n  r_in: 12\n");
  EXPECT_NE(why.find("duplicate key 'r_in'"), std::string::npos) << why;
  EXPECT_NE(why.find("line 3"), std::string::npos) << why;
  // The same key in two different maps is fine.
  EXPECT_EQ(yaml_refusal("a: {x: 1}\nb: {x: 2}\n"), "");
}

TEST(YamlLimits, OversizedFileIsRefusedWithoutReadingIt) {
  const fs::path dir = fresh_dir("big");
  {
    std::ofstream out(dir / "big.yaml");
    out << "a: \"";
    out << std::string(2u << 20, 'x');
    out << "\"\n";
  }
  try {
    load_yaml_file((dir / "big.yaml").string());
    FAIL() << "accepted";
  } catch (const YAML::Exception& e) {
    EXPECT_NE(std::string(e.what()).find("more than the 1048576 accepted"), std::string::npos) << e.what();
  }
}

TEST(YamlLimits, FifoIsRefusedInsteadOfBlocking) {
  const fs::path dir = fresh_dir("fifo");
  ASSERT_EQ(::mkfifo((dir / "p.yaml").c_str(), 0600), 0);
  try {
    load_yaml_file((dir / "p.yaml").string());
    FAIL() << "accepted";
  } catch (const YAML::Exception& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_parameter_file((dir / "p.yaml").string()), ParameterFileError);
  EXPECT_THROW(load_scenario((dir / "p.yaml").string()), ScenarioError);
}

// Found by fuzz_scenario_file: a vector element that is not a number escaped as yaml-cpp's own
// exception instead of a ScenarioError naming the line.
TEST(YamlLimits, ScenarioVectorOfNonNumbersIsRefusedWithItsLine) {
  const fs::path dir = fresh_dir("scenario_vector");
  std::ofstream(dir / "s.yaml") << "name: s\nframes: 1\nrate_hz: 10\ntrajectory:\n  keyframes:\n"
                                   "    - {t: 0.0, position: [0, 0, 0]}\nobjects:\n"
                                   "  - {type: rectangle, name: floor, centre: [0, 0*9, 4], size: [8, 10]}\n";
  try {
    load_scenario((dir / "s.yaml").string());
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("'centre' must hold numbers"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(":8"), std::string::npos) << e.what();
  }
}

// Found by fuzz_scenario_file in CI: a wall opening without `size` (an absent key is an invalid node
// in yaml-cpp, whose type query throws) ended the program instead of naming the opening's line.
TEST(YamlLimits, ScenarioOpeningWithoutSizeIsRefusedWithItsLine) {
  const fs::path dir = fresh_dir("scenario_opening");
  std::ofstream(dir / "s.yaml") << "name: s\nframes: 1\nrate_hz: 10\ntrajectory:\n  keyframes:\n"
                                   "    - {t: 0.0, position: [0, 0, 0]}\nobjects:\n"
                                   "  - type: wall\n    centre: [0, 0, 4]\n    size: [8, 3]\n    openings:\n"
                                   "      - {offset: [0, 0]}\n";
  try {
    load_scenario((dir / "s.yaml").string());
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("missing 'size'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(":12"), std::string::npos) << e.what();
  }
}

TEST(YamlLimits, DeepNestingAndNodeBudgetAreRefused) {
  EXPECT_NE(yaml_refusal(std::string(100, '[') + std::string(100, ']')).find("nested deeper than 64"), std::string::npos);
  YamlLimits small;
  small.max_nodes = 10;
  try {
    load_yaml_text("[1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]", small);
    FAIL() << "accepted";
  } catch (const YAML::Exception& e) {
    EXPECT_NE(std::string(e.what()).find("more than 10 YAML nodes"), std::string::npos) << e.what();
  }
}

TEST(YamlLimits, OrdinaryFilesStillLoad) {
  const YAML::Node n = load_yaml_text("camera: {width: 640, height: 480}\nlist: [1, 2]\n");
  EXPECT_EQ(n["camera"]["width"].as<int>(), 640);
  EXPECT_EQ(n["list"].size(), 2u);
  for (const char* preset : {"preset1", "preset2", "preset3"}) {
    EXPECT_NO_THROW(load_pipeline_parameters(std::string(GLASSFUSE_CONFIG_DIR) + "/presets/" + preset + ".yaml"));
  }
  for (const auto& entry : fs::directory_iterator(std::string(GLASSFUSE_CONFIG_DIR) + "/scenarios")) {
    if (entry.path().filename() != "suite.yaml") {
      EXPECT_NO_THROW(load_scenario(entry.path().string())) << entry.path();
    }
  }
}

// A valid two-frame dataset whose files a test then breaks.
class DatasetInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fresh_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    DatasetInfo info;
    info.width = 32;
    info.height = 24;
    info.intrinsics = {30, 30, 15.5, 11.5};
    DatasetWriter writer(dir_.string(), info);
    const cv::Mat depth(24, 32, CV_16UC1, cv::Scalar(1500)), mask(24, 32, CV_8UC1, cv::Scalar(0));
    writer.add_frame(0, 1000, depth, mask, cv::Mat());
    writer.add_frame(1, 2000, depth, mask, cv::Mat());
    writer.close();
  }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name) << text; }
  void meta(const std::string& camera, const std::string& rest) {
    write("dataset.yaml", "format: glassfuse-dataset\nversion: 1\ncamera: {" + camera + "}\n" + rest);
  }
  std::string refusal() {
    try {
      Dataset::open(dir_.string());
    } catch (const DatasetError& e) {
      return e.what();
    }
    return "";
  }
  fs::path dir_;
};

const char* const kCamera = "width: 32, height: 24, fx: 30, fy: 30, cx: 15.5, cy: 11.5";

TEST_F(DatasetInput, NonFiniteOrNonPositivePhysicalValuesAreRefused) {
  meta(kCamera, "depth_scale: .inf\n");
  EXPECT_NE(refusal().find("'depth_scale' must be finite"), std::string::npos) << refusal();
  meta(kCamera, "depth_scale: .nan\n");
  EXPECT_NE(refusal().find("'depth_scale' must be finite"), std::string::npos) << refusal();
  meta("width: 32, height: 24, fx: -30, fy: 30, cx: 15.5, cy: 11.5", "depth_scale: 0.001\n");
  EXPECT_NE(refusal().find("'fx' must be > 0"), std::string::npos) << refusal();
  meta("width: 32, height: 24, fx: 30, fy: 30, cx: .nan, cy: 11.5", "depth_scale: 0.001\n");
  EXPECT_NE(refusal().find("'cx' must be finite"), std::string::npos) << refusal();
  meta("width: 32, height: 24, fx: 30, fy: 30, cx: 15.5, cy: 11.5, width: 64", "depth_scale: 0.001\n");
  EXPECT_NE(refusal().find("duplicate key 'width'"), std::string::npos) << refusal();
}

TEST_F(DatasetInput, SonarLimitsMustBeOrderedAndFinite) {
  meta(kCamera, "depth_scale: 0.001\nsonar: {min_range: 7, max_range: 6.45, field_of_view: 0.35}\n");
  EXPECT_NE(refusal().find("0 <= min_range < max_range"), std::string::npos) << refusal();
  meta(kCamera, "depth_scale: 0.001\nsonar: {min_range: .nan, max_range: 6.45, field_of_view: 0.35}\n");
  EXPECT_NE(refusal().find("'min_range' must be finite"), std::string::npos) << refusal();
  write("sonar.csv", "stamp_ns,range_m\n900,nan\n");
  meta(kCamera, "depth_scale: 0.001\n");
  EXPECT_NE(refusal().find("sonar.csv:2: range_m 'nan' is not a finite number"), std::string::npos) << refusal();
}

TEST_F(DatasetInput, PathsMustStayInsideTheDatasetFolder) {
  const fs::path outside = dir_.parent_path() / "glassfuse_limits_outside.png";
  cv::imwrite(outside.string(), cv::Mat(24, 32, CV_16UC1, cv::Scalar(1)));
  write("frames.csv", "index,stamp_ns,depth,gt_mask\n0,1000,../glassfuse_limits_outside.png,\n");
  EXPECT_NE(refusal().find("frames.csv:2: depth '../glassfuse_limits_outside.png' contains '..'"), std::string::npos)
      << refusal();
  write("frames.csv", "index,stamp_ns,depth,gt_mask\n0,1000," + outside.string() + ",\n");
  EXPECT_NE(refusal().find("is absolute"), std::string::npos) << refusal();
  fs::create_symlink(outside, dir_ / "depth" / "link.png");
  write("frames.csv", "index,stamp_ns,depth,gt_mask\n0,1000,depth/link.png,\n");
  EXPECT_NE(refusal().find("leads outside the folder"), std::string::npos) << refusal();
}

TEST_F(DatasetInput, OnlyRegularFilesAreOpened) {
  ASSERT_EQ(::mkfifo((dir_ / "depth" / "fifo.png").c_str(), 0600), 0);
  write("frames.csv", "index,stamp_ns,depth,gt_mask\n0,1000,depth/fifo.png,\n");
  EXPECT_NE(refusal().find("'depth/fifo.png' is not a regular file"), std::string::npos) << refusal();
  fs::remove(dir_ / "frames.csv");
  ASSERT_EQ(::mkfifo((dir_ / "frames.csv").c_str(), 0600), 0);
  EXPECT_NE(refusal().find("frames.csv: not a regular file"), std::string::npos) << refusal();
}

TEST_F(DatasetInput, IndicesAreSixtyFourBitNonNegativeAndUnique) {
  write("frames.csv", "index,stamp_ns,depth,gt_mask\n99999999999,9223372036854775807,depth/000000.png,\n");
  const Dataset d = Dataset::open(dir_.string());
  ASSERT_EQ(d.frames().size(), 1u);
  EXPECT_EQ(d.frames()[0].index, 99999999999LL);
  EXPECT_EQ(d.frames()[0].stamp_ns, 9223372036854775807LL);
  EXPECT_EQ(frame_file(d.frames()[0].index), "99999999999.png");
  write("frames.csv", "index,stamp_ns,depth,gt_mask\n-4,1000,depth/000000.png,\n");
  EXPECT_NE(refusal().find("index -4 is negative"), std::string::npos) << refusal();
  write("frames.csv", "index,stamp_ns,depth,gt_mask\n0,1000,depth/000000.png,\n0,2000,depth/000001.png,\n");
  EXPECT_NE(refusal().find("frames.csv:3: index 0 appears twice"), std::string::npos) << refusal();
  write("frames.csv", "index,stamp_ns,depth,gt_mask\n0,99999999999999999999,depth/000000.png,\n");
  EXPECT_NE(refusal().find("does not fit in 64 bits"), std::string::npos) << refusal();
}

// A 20000x20000 PNG header: refused from its 33 header bytes, never decoded (856 MB before).
TEST_F(DatasetInput, HugePngIsRefusedFromItsHeader) {
  std::vector<uint8_t> png;
  cv::imencode(".png", cv::Mat(24, 32, CV_16UC1, cv::Scalar(1)), png);
  const uint32_t side = 20000;
  for (int i = 0; i < 4; ++i) png[16 + i] = png[20 + i] = static_cast<uint8_t>(side >> (24 - 8 * i));
  std::ofstream(dir_ / "depth" / "000001.png", std::ios::binary).write(reinterpret_cast<const char*>(png.data()),
                                                                        static_cast<std::streamsize>(png.size()));
  EXPECT_NE(refusal().find("20000x20000 does not match dataset.yaml camera 32x24"), std::string::npos) << refusal();
  std::ofstream(dir_ / "depth" / "000001.png") << "not a png at all, just text that is long enough";
  EXPECT_NE(refusal().find("not a PNG file"), std::string::npos) << refusal();
}

}  // namespace
}  // namespace glassfuse::io
