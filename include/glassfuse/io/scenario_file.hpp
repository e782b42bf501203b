#pragma once
// Scenario files for the simulator (config/scenarios/*.yaml; format in docs/simulator.md).
#include <stdexcept>
#include <string>

#include "glassfuse/sim/scenario.hpp"

namespace glassfuse::io {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Unknown keys are refused (a typo must not silently fall back to a default).
sim::Scenario load_scenario(const std::string& path);

}  // namespace glassfuse::io
