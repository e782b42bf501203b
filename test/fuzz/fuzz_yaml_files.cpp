// libFuzzer: parameter files, scenario files and map files (a prior map) from outside bytes
// (FUZZ_SCENARIO, FUZZ_MAP_FILE select the reader). Every input is refused with the library's error or accepted; nothing else.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "glassfuse/errors.hpp"
#include "glassfuse/io/map_file.hpp"
#include "glassfuse/io/parameter_file.hpp"
#include "glassfuse/io/scenario_file.hpp"

namespace fs = std::filesystem;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const fs::path path = fs::temp_directory_path() / ("glassfuse_fuzz_yaml_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(reinterpret_cast<const char*>(data),
                                                                static_cast<std::streamsize>(size));
#if defined(FUZZ_MAP_FILE)
  try {
    glassfuse::PaneMap map;  // what a node does with an accepted file
    map.load_prior(glassfuse::io::prior_panes(glassfuse::io::read_map_file(path.string())));
  } catch (const glassfuse::io::DatasetError&) {
  }
#elif defined(FUZZ_SCENARIO)
  try {
    glassfuse::io::load_scenario(path.string());
  } catch (const glassfuse::io::ScenarioError&) {
  }
#else
  try {
    glassfuse::io::load_pipeline_parameters(path.string());
  } catch (const glassfuse::io::ParameterFileError&) {
  } catch (const glassfuse::ParameterError&) {
  }
#endif
  return 0;
}
