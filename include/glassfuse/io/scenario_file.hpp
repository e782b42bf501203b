#pragma once
// Scenario files for the simulator (config/scenarios/*.yaml; format in docs/simulator.md).
#include <stdexcept>
#include <string>
#include <yaml-cpp/yaml.h>

#include "glassfuse/sim/scenario.hpp"

namespace glassfuse::io {

class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Unknown keys are refused (a typo must not silently fall back to a default).
sim::Scenario load_scenario(const std::string& path);

// A `sensor:` map (docs/simulator.md, "The physical sensor model") read over `model`: what a
// scenario's own key does, for a suite row that sweeps the model. `where` names it in errors.
void read_sensor_model(const std::string& where, const YAML::Node& node, sim::ToFSensorModel& model);

}  // namespace glassfuse::io
