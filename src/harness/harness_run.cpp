#include "harness/harness_run.hpp"

#include <algorithm>
#include <cstdio>

#include "harness/lockstep_runner.hpp"
#include "harness/process_runner.hpp"

namespace ius::harness {

namespace {
bool hasAny(const Scenario& s, const std::vector<std::string>& tags) {
  return std::any_of(tags.begin(), tags.end(), [&s](const std::string& t) { return s.hasTag(t); });
}
}  // namespace

bool selected(const Scenario& s, const RunSelection& selection) {
  if (s.mode == Mode::kLockstep && !selection.lockstep) return false;
  if (s.mode == Mode::kProcesses && !selection.processes) return false;
  if (!selection.only.empty() &&
      std::find(selection.only.begin(), selection.only.end(), s.name) == selection.only.end()) {
    return false;
  }
  if (!selection.with_tags.empty() && !hasAny(s, selection.with_tags)) return false;
  return !hasAny(s, selection.without_tags);
}

ScenarioResult runScenario(const Scenario& scenario, const RunContext& context) {
  try {
    return scenario.mode == Mode::kLockstep ? runLockstep(scenario, context)
                                            : runProcesses(scenario, context);
  } catch (const std::exception& e) {
    ScenarioResult r = resultFor(scenario);
    r.expect(false, std::string("the run failed: ") + e.what());
    return r;
  }
}

std::vector<ScenarioResult> runScenarios(const std::vector<Scenario>& scenarios,
                                         const RunSelection& selection, const RunContext& context,
                                         bool print_progress) {
  std::vector<ScenarioResult> results;
  for (const Mode mode : {Mode::kLockstep, Mode::kProcesses}) {
    for (const Scenario& s : scenarios) {
      if (s.mode != mode || !selected(s, selection)) continue;
      results.push_back(runScenario(s, context));
      const ScenarioResult& r = results.back();
      if (print_progress) {
        std::printf("harness_scenario %s %s %s %.1f s\n", r.name.c_str(), toString(r.mode),
                    r.passed ? "pass" : "FAIL", r.wall_s);
        for (const std::string& f : r.failures) std::printf("  failed: %s\n", f.c_str());
        std::fflush(stdout);
      }
    }
  }
  return results;
}

}  // namespace ius::harness
