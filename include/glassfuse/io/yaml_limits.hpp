#pragma once
// YAML from outside (parameter, scenario, suite files, dataset.yaml) read under limits, so a small
// hostile file cannot grow without bound: a size cap, no aliases (an "alias bomb" of a few hundred
// bytes expands to gigabytes), no duplicate keys (yaml-cpp lets the later one win silently), a node
// budget and a nesting depth. Refusals are YAML::ParserException (a YAML::Exception), so callers
// that already catch yaml-cpp's errors report them the same way, with the line.
#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

namespace glassfuse::io {

struct YamlLimits {
  size_t max_bytes = 1 << 20;   // 1 MiB: the largest shipped file is ~4 KiB
  size_t max_nodes = 100000;    // scalars, maps and sequences together
  size_t max_depth = 64;        // nesting of maps and sequences
};

// The file must be a regular file (a FIFO or device would block or never end) within max_bytes.
YAML::Node load_yaml_file(const std::string& path, const YamlLimits& limits = {});
YAML::Node load_yaml_text(const std::string& text, const YamlLimits& limits = {});

// The bytes of a regular file of at most max_bytes; throws std::runtime_error naming the file.
std::string read_regular_file(const std::string& path, size_t max_bytes);

}  // namespace glassfuse::io
