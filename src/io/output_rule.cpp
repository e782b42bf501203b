#include "glassfuse/io/output_rule.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include "glassfuse/io/atomic_file.hpp"
#include "glassfuse/io/echoed.hpp"
#include "glassfuse/io/safe_paths.hpp"
#include "glassfuse/io/yaml_limits.hpp"

namespace glassfuse::io {

namespace fs = std::filesystem;

namespace {

constexpr const char* kOpenLine = "glassfuse output folder";
constexpr const char* kSealedLine = "sealed";

enum class Manifest { missing, open, sealed };

// The manifest's state and, when sealed, the names it lists.
Manifest read_manifest(const fs::path& dir, std::set<std::string>& names) {
  const fs::path path = dir / kManifestName;
  std::error_code error;
  if (!fs::is_regular_file(fs::symlink_status(path, error))) return Manifest::missing;
  std::string text;
  try {
    text = read_regular_file(path.string(), 1 << 20);
  } catch (const std::runtime_error&) {
    return Manifest::missing;
  }
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != kOpenLine) return Manifest::missing;
  if (!std::getline(in, line) || line != kSealedLine) return Manifest::open;
  while (std::getline(in, line)) {
    if (!line.empty()) names.insert(line);
  }
  return Manifest::sealed;
}

bool holds_glassfuse_files(const fs::path& dir) {
  std::error_code error;
  return fs::is_regular_file(dir / "dataset.yaml", error) || fs::is_regular_file(dir / "frames.csv", error) ||
         fs::is_regular_file(dir / "map_metrics.yaml", error);  // what `glassfuse map` writes
}

bool is_temporary(const std::string& name) {
  const auto ends_with = [&](const std::string& tail) {
    return name.size() >= tail.size() && name.compare(name.size() - tail.size(), tail.size(), tail) == 0;
  };
  return name.size() > 1 && name[0] == '.' && (ends_with(".tmp") || ends_with(".glassfuse-new"));
}

}  // namespace

const std::vector<std::string>& glassfuse_entry_names() {
  static const std::vector<std::string> names = {
      // dataset folders (DatasetWriter, simulate, import)
      "dataset.yaml", "frames.csv", "sonar.csv", "poses.csv", "scene.yaml", "truth.csv", "depth", "gt", "gt_depth",
      "amplitude",
      // result folders (ResultWriter, process, record)
      "fused", "mask", "source", "map.yaml", "map.yaml.tmp", "dataset_id",
      // map folders (map)
      "result", "baseline.bt", "fused.bt", "map_metrics.yaml", "top.png", "side.png",
      // demo and eval folders
      "dataset", "recorded", "offline", "figure.png", "datasets", "results", "maps", "figures"};
  return names;
}

std::vector<std::string> removable_entries(const std::string& out) {
  std::set<std::string> listed;
  const Manifest manifest = read_manifest(out, listed);
  if (manifest == Manifest::missing) {
    // A folder of an older glassfuse (no manifest) is recognised by its files, as before; a folder
    // of datasets one level down is not (a user's folder of flights looks just like it).
    bool demo_like = false;  // what `demo` writes: dataset/, recorded/, offline/
    for (const char* sub : {"dataset", "recorded", "offline"}) demo_like = demo_like || holds_glassfuse_files(fs::path(out) / sub);
    if (!holds_glassfuse_files(out) && !demo_like) {
      throw PathError("output '" + out + "' is not a glassfuse dataset or result folder (no " + kManifestName +
                      ", dataset.yaml, frames.csv or map_metrics.yaml); --overwrite only empties those");
    }
  }
  if (manifest != Manifest::sealed) listed.insert(glassfuse_entry_names().begin(), glassfuse_entry_names().end());
  listed.insert(kManifestName);
  std::vector<std::string> entries;
  for (const auto& entry : fs::directory_iterator(out)) {
    const std::string name = entry.path().filename().string();
    if (!listed.count(name) && !is_temporary(name)) {
      throw PathError("output '" + out + "' holds '" + echoed(name) +
                      "', which glassfuse did not write there; --overwrite removes only what glassfuse wrote "
                      "(its manifest " + kManifestName + "): move it away or choose another folder");
    }
    entries.push_back(entry.path().string());
  }
  return entries;
}

void check_output_file(const std::string& out, const std::vector<std::string>& inputs, bool overwrite, const OwnedFile& owned) {
  check_not_an_input(out, inputs);
  std::error_code error;
  const auto link = fs::symlink_status(out, error);
  if (!fs::exists(link)) {
    const fs::path parent = fs::absolute(out).parent_path();
    if (!fs::is_directory(parent, error)) throw PathError("output '" + out + "': its folder " + parent.string() + " does not exist");
    return;
  }
  if (fs::is_symlink(link)) throw PathError("output '" + out + "' is a symbolic link; name the file itself");
  if (!fs::is_regular_file(link)) {
    throw PathError("output '" + out + "' exists and is not a regular file (a device, FIFO or folder is never replaced)");
  }
  if (!overwrite) throw PathError("output '" + out + "' exists; choose a new name or pass --overwrite to replace it");
  if (owned && !owned(out)) {
    throw PathError("output '" + out + "' exists and is not a file glassfuse wrote; --overwrite replaces only those");
  }
}

void seal_manifest(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name != kManifestName && !is_temporary(name)) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  std::string text = std::string(kOpenLine) + "\n" + kSealedLine + "\n";
  for (const auto& n : names) text += n + "\n";
  write_file_atomically((fs::path(dir) / kManifestName).string(), text);
}

OutputFolder::OutputFolder(const std::string& out, const std::vector<std::string>& inputs, bool overwrite) : out_(out) {
  std::error_code error;
  created_ = !fs::exists(fs::symlink_status(out, error));
  prepare_output_dir(out, inputs, overwrite);
  // Not created here: the writers make the folder appear whole (ResultWriter renames a staged one
  // into place), so a run killed at any moment never leaves a folder without frames.csv.
}

OutputFolder::~OutputFolder() {
  if (committed_) return;
  std::error_code error;
  // Everything here is this run's: the folder was new, empty or emptied when it began.
  if (created_) {
    fs::remove_all(out_, error);
    return;
  }
  for (const auto& entry : fs::directory_iterator(out_, error)) fs::remove_all(entry.path(), error);
}

void OutputFolder::commit() {
  std::error_code error;
  if (fs::is_directory(out_, error)) seal_manifest(out_);
  committed_ = true;
}

}  // namespace glassfuse::io
