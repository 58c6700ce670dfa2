// The harness run by ctest: the lockstep scenarios tagged `smoke` (a contact scan, a force limit,
// an F/T spike, a lost drive, an overrun and the operator's stop), each judged on its figures.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <filesystem>
#include <string>

#include "harness/harness_run.hpp"
#include "harness/scenario_loader.hpp"

using namespace ius::harness;

TEST_CASE("harness smoke: the smoke scenarios pass in lockstep", "[harness]") {
  const auto all = loadScenarios(std::string(IUS_SOURCE_DIR) + "/tests/scenarios");
  RunContext context;
  context.source_dir = IUS_SOURCE_DIR;
  context.scratch_dir = "/tmp/ius-harness-smoke-" + std::to_string(getpid());
  RunSelection selection;
  selection.processes = false;
  selection.with_tags = {"smoke"};
  const auto results = runScenarios(all, selection, context, false);
  std::filesystem::remove_all(context.scratch_dir);
  CHECK(results.size() >= 5);
  for (const ScenarioResult& r : results) {
    std::string failures;
    for (const std::string& f : r.failures) failures += "\n  " + f;
    INFO(r.name << failures);
    CHECK(r.passed);
    const Figure* peak = r.find("peak_force_n");
    REQUIRE(peak != nullptr);
    CHECK(peak->value <= 1.1 * r.find("force_limit_n")->value);
  }
}
