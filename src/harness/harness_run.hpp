#pragma once
// A harness run over a set of scenarios: the lockstep set first, then the process set, each in
// file-name order, filtered by mode, names and tags; a line per scenario on stdout as it ends.
#include <string>
#include <vector>

#include "harness/run_context.hpp"
#include "harness/scenario.hpp"
#include "harness/scenario_result.hpp"

namespace ius::harness {

struct RunSelection {
  bool lockstep = true;
  bool processes = true;
  std::vector<std::string> only;          // scenario names; empty: all
  std::vector<std::string> with_tags;     // a scenario must carry one of these; empty: any
  std::vector<std::string> without_tags;  // left out when it carries one of these
};

bool selected(const Scenario& scenario, const RunSelection& selection);

// Runs one scenario in its mode; never throws (a failure to run is a failed result).
ScenarioResult runScenario(const Scenario& scenario, const RunContext& context);

std::vector<ScenarioResult> runScenarios(const std::vector<Scenario>& scenarios,
                                         const RunSelection& selection, const RunContext& context,
                                         bool print_progress = true);

}  // namespace ius::harness
