#pragma once
// The one output rule of every command that writes (docs/dataset.md, "Outputs"):
// - an existing target is refused unless --overwrite;
// - a target that is, lies inside or contains an input is refused always;
// - only regular files, or folders glassfuse wrote, are ever replaced (never a device, a FIFO, a
//   symbolic link to one, or a folder of the user's);
// - files are written under a temporary name and renamed (atomic_file.hpp);
// - --overwrite removes only what glassfuse wrote: each output folder holds a manifest
//   (.glassfuse-manifest) naming its entries, written when the run ends; an entry it does not name
//   (a user's notes.txt, a dataset someone put inside) makes --overwrite refuse, before anything
//   is removed. A folder without one (a run killed, an older glassfuse) may lose only the names
//   glassfuse's writers use.
#include <functional>
#include <string>
#include <vector>

namespace glassfuse::io {

constexpr const char* kManifestName = ".glassfuse-manifest";

// Whether an existing regular file is one glassfuse wrote (e.g. an MCAP whose header names
// glassfuse); empty: any regular file may be replaced with --overwrite.
using OwnedFile = std::function<bool(const std::string& path)>;

// For a file output: refuses (PathError) an empty path, one that is, lies inside or contains an
// input, an existing non-regular file (a device: `--mcap /dev/full` as root replaced the node), an
// existing file without `overwrite`, and with it one `owned` says is not glassfuse's. Changes nothing.
void check_output_file(const std::string& out, const std::vector<std::string>& inputs, bool overwrite,
                       const OwnedFile& owned = {});

// An output folder for one run. The constructor applies the rule (check_output_dir) and empties
// the folder of what glassfuse wrote when `overwrite`; the writers create it (whole, see
// ResultWriter). commit() writes the sealed manifest naming the entries then present; a folder a
// run killed left without one is judged by its files (glassfuse_entry_names). Destroyed without commit() (the run failed or
// was refused part-way), it removes what the run wrote, so no partial output is left: the folder
// itself if the run created it, else the entries it added.
class OutputFolder {
 public:
  OutputFolder(const std::string& out, const std::vector<std::string>& inputs, bool overwrite);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;
  void commit();
  const std::string& path() const { return out_; }

 private:
  std::string out_;
  bool created_ = false, committed_ = false;
};

// Writes DIR's manifest naming every entry now at its top (sealed). For writers whose folder
// appears whole by a rename (import's staging folder).
void seal_manifest(const std::string& dir);

// With --overwrite: the entries of the existing folder `out` that may be removed, all of them, or
// PathError naming the first that glassfuse did not write (check_output_dir calls this).
std::vector<std::string> removable_entries(const std::string& out);

// The names an open manifest (a run interrupted, or a folder of an older glassfuse) lets
// --overwrite remove: those glassfuse's writers use at the top of their folders.
const std::vector<std::string>& glassfuse_entry_names();

}  // namespace glassfuse::io
