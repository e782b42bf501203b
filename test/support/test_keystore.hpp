#pragma once
// A DDS-Security keystore of a test's (or a benchmark's) own, under `parent`, with the enclaves it
// names (security/keystore.hpp); per process, since ctest runs tests two at a time.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "glassfuse/security/keystore.hpp"

namespace glassfuse::test {

using Enclaves = std::vector<std::pair<const char*, security::Role>>;

// The onboard node, its sensors and a ground station: the enclaves most tests need.
inline Enclaves node_sensors_ground() {
  return {{"/onboard", security::Role::kOnboard}, {"/sensors", security::Role::kSensors}, {"/ground", security::Role::kGround}};
}

inline std::string make_test_keystore(const std::string& parent, const std::string& name, const Enclaves& enclaves) {
  const std::string dir = (std::filesystem::path(parent) / (name + "_" + std::to_string(::getpid()))).string();
  std::filesystem::remove_all(dir);
  security::create_keystore(dir);
  for (const auto& [enclave, role] : enclaves) {
    security::EnclaveOptions o;
    o.role = role;
    security::create_enclave(dir, enclave, o);
  }
  return dir;
}

}  // namespace glassfuse::test
