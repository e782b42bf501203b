#include "glassfuse/io/safe_paths.hpp"

#include "glassfuse/io/echoed.hpp"
#include "glassfuse/io/output_rule.hpp"

#include <filesystem>
#include <system_error>

namespace glassfuse::io {

namespace fs = std::filesystem;

namespace {

// Absolute, with symbolic links of the existing part resolved, so two spellings of one folder
// (a/../b, a symlink) compare equal.
fs::path resolved(const std::string& path) {
  std::error_code error;
  fs::path p = fs::weakly_canonical(fs::absolute(path), error);
  if (error) p = fs::absolute(path).lexically_normal();
  // No trailing separator: "a/" and "a" are the same folder.
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

bool is_within(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

}  // namespace

void check_not_an_input(const std::string& out, const std::vector<std::string>& inputs) {
  if (out.empty()) throw PathError("the output is an empty path (give a name)");
  const fs::path target = resolved(out);
  for (const auto& input : inputs) {
    if (input.empty()) continue;
    const fs::path source = resolved(input);
    if (target == source) throw PathError("output '" + out + "' is the input '" + input + "'; choose another path");
    if (is_within(target, source)) {
      throw PathError("output '" + out + "' lies inside the input '" + input + "'; choose a path outside it");
    }
    if (is_within(source, target)) {
      throw PathError("output '" + out + "' contains the input '" + input + "'; writing it could destroy the input");
    }
  }
}

void check_output_dir(const std::string& out, const std::vector<std::string>& inputs, bool overwrite) {
  check_not_an_input(out, inputs);
  std::error_code error;
  const auto status = fs::symlink_status(out, error);
  if (!fs::exists(status)) return;
  if (fs::is_symlink(status) && !fs::is_directory(fs::status(out, error))) {
    throw PathError("output '" + out + "' is a symbolic link to something that is not a folder");
  }
  if (!fs::is_directory(fs::status(out, error))) throw PathError("output '" + out + "' exists and is not a folder");
  if (fs::is_empty(out, error) && !error) return;
  if (!overwrite) {
    throw PathError("output '" + out + "' exists and is not empty; choose a new folder or pass --overwrite to empty it");
  }
  removable_entries(out);  // refuses a folder holding anything glassfuse did not write
}

void prepare_output_dir(const std::string& out, const std::vector<std::string>& inputs, bool overwrite) {
  check_output_dir(out, inputs, overwrite);
  std::error_code error;
  if (!fs::is_directory(out, error) || fs::is_empty(out, error)) return;
  for (const auto& entry : removable_entries(out)) {
    fs::remove_all(entry, error);
    if (error) throw PathError(entry + ": cannot remove: " + error.message());
  }
}

std::string confined_path(const std::string& root, const std::string& relative) {
  const fs::path rel(relative);
  if (relative.empty()) throw PathError("an empty path");
  if (rel.is_absolute()) throw PathError("'" + echoed(relative) + "' is absolute; paths must be relative to the folder");
  for (const auto& part : rel) {
    if (part == "..") throw PathError("'" + echoed(relative) + "' contains '..'; paths must stay inside the folder");
  }
  const fs::path full = fs::path(root) / rel;
  // A symbolic link inside the folder may still point out of it.
  if (!is_within(resolved(full.string()), resolved(root))) {
    throw PathError("'" + echoed(relative) + "' leads outside the folder (symbolic link)");
  }
  return full.string();
}

}  // namespace glassfuse::io
