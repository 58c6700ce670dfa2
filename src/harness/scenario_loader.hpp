#pragma once
// Loads a scenario file strictly, as the board loader loads a board: an unknown key, a missing
// field or a bad value is refused with one line naming the file, the field and the value, e.g.
//   tests/scenarios/x.yaml: timeline[2].fault = 'ft_spik': expected one of ft_spike, ...
// Start-up only (allocates, throws).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "harness/scenario.hpp"

namespace ius::harness {

struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The faults each mode knows (the loader refuses others for that mode).
const std::vector<std::string>& lockstepFaults();
const std::vector<std::string>& processFaults();

// Throws ScenarioError.
Scenario loadScenario(const std::filesystem::path& file);
// Every *.yaml under `dir`, sorted by name. Throws ScenarioError on the first bad file.
std::vector<Scenario> loadScenarios(const std::filesystem::path& dir);

}  // namespace ius::harness
