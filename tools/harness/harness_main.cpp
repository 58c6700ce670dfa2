// ius-harness: the safety-limit test harness (issue 11). Runs the scenario files in lockstep
// (one process, simulated time) and as processes (ius-sim and ius-control), writes
// <out>/report.md and <out>/report.json, and ends with
//   harness_scenarios_passed N
//   harness_scenarios_failed N
// exiting 1 when any scenario failed, 2 on bad arguments or a scenario file that does not load.
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "common/command_line.hpp"
#include "harness/harness_run.hpp"
#include "harness/report.hpp"
#include "harness/scenario_loader.hpp"

int main(int argc, char** argv) {
  using namespace ius::harness;
  CLI::App app{"ius-harness: drives every safety limit past and every fault in, and measures"};
  std::string source_dir = IUS_HARNESS_SOURCE_DIR;
  std::string scenarios_dir;
  std::string out_dir = "build/harness";
  std::string mode = "all";
  RunSelection selection;
  RunContext context;
  context.sim_binary = IUS_HARNESS_SIM_BIN;
  context.control_binary = IUS_HARNESS_CONTROL_BIN;
  bool list = false;
  app.add_option("--source-dir", source_dir, "source tree (boards/, tests/scenarios/)");
  app.add_option("--scenarios", scenarios_dir,
                 "scenario folder (default <source>/tests/scenarios)");
  app.add_option("--out", out_dir, "report folder");
  app.add_option("--mode", mode, "lockstep, processes or all")
      ->check(CLI::IsMember({"all", "lockstep", "processes"}));
  app.add_option("--only", selection.only, "run only these scenarios (names)");
  app.add_option("--tag", selection.with_tags, "run only scenarios with one of these tags");
  app.add_option("--exclude-tag", selection.without_tags, "leave out scenarios with these tags");
  app.add_option("--sim-bin", context.sim_binary, "ius-sim");
  app.add_option("--control-bin", context.control_binary, "ius-control");
  app.add_flag("--verbose", context.verbose, "print steps and replies as they happen");
  app.add_flag("--list", list, "list the selected scenarios and exit");
  if (const auto exit = ius::cli::parse(app, argc, argv)) return *exit;
  selection.lockstep = mode != "processes";
  selection.processes = mode != "lockstep";
  if (scenarios_dir.empty()) scenarios_dir = source_dir + "/tests/scenarios";
  context.source_dir = source_dir;
  context.scratch_dir = out_dir + "/scratch";

  std::vector<Scenario> scenarios;
  try {
    scenarios = loadScenarios(scenarios_dir);
  } catch (const ScenarioError& e) {
    std::fprintf(stderr, "ius-harness: %s\n", e.what());
    return ius::cli::kUsageExitCode;
  }
  if (list) {
    for (const Scenario& s : scenarios) {
      if (selected(s, selection)) std::printf("%s %s\n", s.name.c_str(), toString(s.mode));
    }
    return 0;
  }
  std::filesystem::create_directories(context.scratch_dir);
  const std::vector<ScenarioResult> results = runScenarios(scenarios, selection, context);
  writeReports(results, out_dir);
  std::filesystem::remove_all(context.scratch_dir);
  int passed = 0;
  for (const ScenarioResult& r : results) passed += r.passed;
  const int failed = static_cast<int>(results.size()) - passed;
  std::printf("harness_report %s/report.md\n", out_dir.c_str());
  std::printf("harness_scenarios_passed %d\nharness_scenarios_failed %d\n", passed, failed);
  return failed == 0 && !results.empty() ? 0 : 1;
}
