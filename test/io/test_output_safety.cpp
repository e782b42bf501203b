// Outputs never clobber inputs, and result folders are whole at any moment.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <sys/stat.h>

#include "glassfuse/io/dataset.hpp"
#include "io/fresh_folder.hpp"
#include "glassfuse/io/output_rule.hpp"
#include "glassfuse/io/safe_paths.hpp"

namespace glassfuse::io {
namespace {

namespace fs = std::filesystem;

fs::path fresh_out_dir(const std::string& name) { return test::fresh_folder("out_" + name); }

std::string output_refusal(const fs::path& out, const std::vector<std::string>& inputs, bool overwrite = false) {
  try {
    prepare_output_dir(out.string(), inputs, overwrite);
  } catch (const PathError& e) {
    return e.what();
  }
  return "";
}

TEST(OutputFolder, ThatIsContainsOrLiesInsideAnInputIsRefused) {
  const fs::path root = fresh_out_dir("inputs");
  const fs::path dataset = root / "flight";
  fs::create_directories(dataset);
  std::ofstream(dataset / "dataset.yaml") << "format: glassfuse-dataset\n";
  EXPECT_NE(output_refusal(dataset, {dataset.string()}).find("is the input"), std::string::npos);
  EXPECT_NE(output_refusal(dataset / ".." / "flight/", {dataset.string()}).find("is the input"), std::string::npos);
  EXPECT_NE(output_refusal(dataset / "res", {dataset.string()}).find("lies inside the input"), std::string::npos);
  EXPECT_NE(output_refusal(root, {dataset.string()}).find("contains the input"), std::string::npos);
  // A parameter file is an input too.
  EXPECT_NE(output_refusal(root, {(dataset / "dataset.yaml").string()}).find("contains the input"), std::string::npos);
  fs::create_directory_symlink(dataset, root / "alias");
  EXPECT_NE(output_refusal(root / "alias", {dataset.string()}).find("is the input"), std::string::npos);
  EXPECT_TRUE(fs::exists(dataset / "dataset.yaml"));
  EXPECT_EQ(output_refusal(root / "result", {dataset.string()}), "");
}

TEST(OutputFolder, EmptyPathAndNonFolderAreRefused) {
  EXPECT_NE(output_refusal("", {}).find("empty path"), std::string::npos);
  const fs::path root = fresh_out_dir("file");
  std::ofstream(root / "plain") << "x";
  EXPECT_NE(output_refusal(root / "plain", {}).find("not a folder"), std::string::npos);
}

TEST(OutputFolder, NonEmptyIsRefusedUnlessOverwriteWhichEmptiesIt) {
  const fs::path out = fresh_out_dir("stale");
  std::ofstream(out / "frames.csv") << "index,stamp_ns,fused,mask,detections,processing_us\n";
  fs::create_directories(out / "fused");
  std::ofstream(out / "fused" / "000099.png") << "stale";
  EXPECT_NE(output_refusal(out, {}).find("not empty"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "fused" / "000099.png"));
  EXPECT_EQ(output_refusal(out, {}, true), "");
  EXPECT_TRUE(fs::is_directory(out));
  EXPECT_TRUE(fs::is_empty(out));
}

TEST(OutputFolder, OverwriteNeverEmptiesAFolderThatIsNotGlassfuses) {
  const fs::path out = fresh_out_dir("home");
  std::ofstream(out / "thesis.tex") << "years of work";
  EXPECT_NE(output_refusal(out, {}, true).find("not a glassfuse dataset or result folder"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "thesis.tex"));
}

std::string file_refusal(const fs::path& out, const std::vector<std::string>& inputs, bool overwrite,
                         const OwnedFile& owned = {}) {
  try {
    check_output_file(out.string(), inputs, overwrite, owned);
  } catch (const PathError& e) {
    return e.what();
  }
  return "";
}

// `export --mcap` replaced any file (even DS/frames.csv) and, as root, /dev/full: the one rule now.
TEST(OutputFile, ExistingIsRefusedUnlessOverwriteAndNeverANonRegularFile) {
  const fs::path root = fresh_out_dir("file_rule");
  const fs::path dataset = root / "ds";
  fs::create_directories(dataset);
  std::ofstream(dataset / "frames.csv") << "index,stamp_ns,depth,gt_mask\n";
  EXPECT_NE(file_refusal(dataset / "frames.csv", {dataset.string()}, true).find("lies inside the input"), std::string::npos);
  std::ofstream(root / "old.mcap") << "x";
  EXPECT_NE(file_refusal(root / "old.mcap", {}, false).find("exists; choose a new name or pass --overwrite"), std::string::npos);
  EXPECT_EQ(file_refusal(root / "old.mcap", {}, true), "");
  // With --overwrite, a file the command does not recognise as its own stays.
  EXPECT_NE(file_refusal(root / "old.mcap", {}, true, [](const std::string&) { return false; }).find("not a file glassfuse wrote"),
            std::string::npos);
  EXPECT_NE(file_refusal("/dev/full", {}, true).find("not a regular file"), std::string::npos);
  EXPECT_NE(file_refusal("/dev/null", {}, true).find("not a regular file"), std::string::npos);
  ASSERT_EQ(::mkfifo((root / "pipe").c_str(), 0600), 0);
  EXPECT_NE(file_refusal(root / "pipe", {}, true).find("not a regular file"), std::string::npos);
  fs::create_symlink("/dev/full", root / "link");
  EXPECT_NE(file_refusal(root / "link", {}, true).find("symbolic link"), std::string::npos);
  EXPECT_NE(file_refusal(root / "no" / "such" / "x.mcap", {}, false).find("does not exist"), std::string::npos);
  EXPECT_EQ(file_refusal(root / "new.mcap", {dataset.string()}, false), "");
}

// `process --overwrite` on a folder holding a dataset one level down and a user's notes.txt
// removed both; now it refuses and removes nothing.
TEST(OutputFolder, OverwriteNeverRemovesAUsersNotesOrANestedDataset) {
  const fs::path out = fresh_out_dir("nested");
  fs::create_directories(out / "flight");
  std::ofstream(out / "flight" / "dataset.yaml") << "format: glassfuse-dataset\n";
  std::ofstream(out / "notes.txt") << "calibration notes";
  EXPECT_NE(output_refusal(out, {}, true).find("not a glassfuse dataset or result folder"), std::string::npos);
  // A result folder (frames.csv at its top) with the user's notes added: refused by name.
  std::ofstream(out / "frames.csv") << "index,stamp_ns,fused,mask,detections,processing_us\n";
  EXPECT_NE(output_refusal(out, {}, true).find("holds 'flight', which glassfuse did not write"), std::string::npos);
  fs::remove_all(out / "flight");
  EXPECT_NE(output_refusal(out, {}, true).find("holds 'notes.txt'"), std::string::npos);
  EXPECT_TRUE(fs::exists(out / "notes.txt"));
  EXPECT_TRUE(fs::exists(out / "frames.csv"));
}

TEST(OutputFolder, ASealedManifestNamesExactlyWhatOverwriteRemoves) {
  const fs::path out = fresh_out_dir("sealed") / "res";
  {
    OutputFolder folder(out.string(), {}, false);
    ResultWriter writer(out.string());
    folder.commit();
  }
  EXPECT_TRUE(fs::is_regular_file(out / kManifestName));
  EXPECT_TRUE(fs::is_regular_file(out / "frames.csv"));
  // "map.yaml" is a name glassfuse writes, but this run did not: the sealed manifest does not list it.
  std::ofstream(out / "map.yaml") << "mine";
  EXPECT_NE(output_refusal(out, {}, true).find("holds 'map.yaml'"), std::string::npos);
  fs::remove(out / "map.yaml");
  OutputFolder again(out.string(), {}, true);
  EXPECT_FALSE(fs::exists(out / "frames.csv"));
  again.commit();
}

// `map` left OUT/result behind when it refused: a run that does not commit leaves nothing.
TEST(OutputFolder, ARunThatFailsLeavesNoPartialOutput) {
  const fs::path root = fresh_out_dir("partial");
  try {
    OutputFolder folder((root / "new").string(), {}, false);
    ResultWriter writer((root / "new" / "result").string());
    throw std::runtime_error("scene.yaml refused");
  } catch (const std::runtime_error&) {
  }
  EXPECT_FALSE(fs::exists(root / "new"));
  fs::create_directories(root / "empty");
  try {
    OutputFolder folder((root / "empty").string(), {}, false);
    std::ofstream(root / "empty" / "frames.csv") << "partial";
    throw std::runtime_error("refused");
  } catch (const std::runtime_error&) {
  }
  EXPECT_TRUE(fs::is_directory(root / "empty"));
  EXPECT_TRUE(fs::is_empty(root / "empty"));
}

TEST(ResultFolder, RowsAppearOnlyAfterTheirFilesAndDuplicatesAreRefused) {
  const fs::path out = fresh_out_dir("writer") / "result";
  ResultWriter writer(out.string(), {"seq"});
  // Whole from the start: eval can read an empty result.
  EXPECT_TRUE(read_result(out.string()).empty());
  const cv::Mat fused(4, 6, CV_16UC1, cv::Scalar(1000)), mask(4, 6, CV_8UC1, cv::Scalar(255));
  writer.add(0, 10, fused, mask, 1, 5, {"7"});
  writer.add(99999999999LL, 20, fused, mask, 0, 6, {"8"});
  // On disk now, before close: what a kill -9 would leave.
  const auto rows = read_result(out.string());
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].index, 99999999999LL);
  EXPECT_EQ(rows[1].fused, "fused/99999999999.png");
  EXPECT_EQ(rows[0].seq, 7);
  EXPECT_EQ(rows[0].dataset_index(), 7);
  EXPECT_THROW(writer.add(0, 30, fused, mask, 0, 6, {"9"}), DatasetError);
  EXPECT_EQ(read_result(out.string()).size(), 2u);
  for (const auto& entry : fs::recursive_directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  EXPECT_FALSE(fs::exists(out.parent_path() / ".result.glassfuse-new"));
}

TEST(ResultFolder, TrailingSlashAndAnEmptyExistingFolderWork) {
  const fs::path root = fresh_out_dir("slash");
  ResultWriter slash((root / "a").string() + "/");
  fs::create_directories(root / "b");
  ResultWriter existing((root / "b").string());
  EXPECT_TRUE(read_result((root / "a").string()).empty());
  EXPECT_TRUE(read_result((root / "b").string()).empty());
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), 2);  // no staging left
}

TEST(ResultFolder, IsNeverWrittenIntoANonEmptyFolder) {
  const fs::path out = fresh_out_dir("occupied");
  std::ofstream(out / "frames.csv") << "index,stamp_ns,depth,gt_mask\n";
  EXPECT_THROW(ResultWriter(out.string()), DatasetError);
  std::ifstream in(out / "frames.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "index,stamp_ns,depth,gt_mask");
}

}  // namespace
}  // namespace glassfuse::io
