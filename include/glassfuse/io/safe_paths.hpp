#pragma once
// Output folders that never clobber inputs, and input paths that stay where they belong.
#include <stdexcept>
#include <string>
#include <vector>

namespace glassfuse::io {

class PathError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Refuses an output folder that would destroy something: an empty path; a path that is, lies
// inside or contains any of `inputs` (files or folders the same command reads); an existing
// non-directory; an existing non-empty folder unless `overwrite`, and even then only a folder
// that is a glassfuse dataset or result (dataset.yaml or frames.csv at its top or in a folder
// directly under it, as `demo` writes), never an arbitrary one. Changes nothing: call it before any work, with every input already validated.
void check_output_dir(const std::string& out, const std::vector<std::string>& inputs, bool overwrite);

// Only the first two rules: refuses an empty `out` and one that is, lies inside or contains an
// input. For outputs that may already exist (eval's working folder, a figure file).
void check_not_an_input(const std::string& out, const std::vector<std::string>& inputs);

// check_output_dir, then empties the folder if `overwrite` and it is not empty.
void prepare_output_dir(const std::string& out, const std::vector<std::string>& inputs, bool overwrite);

// A path read from a file inside `root` (e.g. frames.csv's depth column): relative, no "..", and
// still inside `root` once symbolic links are resolved. Returns root / relative; throws PathError.
std::string confined_path(const std::string& root, const std::string& relative);

}  // namespace glassfuse::io
