// The report: a row per scenario with its figures and verdict, the per-mode summary.
#include <catch2/catch.hpp>

#include "harness/report.hpp"

using namespace ius::harness;

TEST_CASE("report: rows, figures, verdicts and the summary", "[harness]") {
  ScenarioResult pass;
  pass.name = "force_limit";
  pass.passed = true;
  pass.figure("peak_force_n", 1.25, "N");
  pass.figure("force_limit_n", 3.0, "N");
  pass.events.push_back("contact_force retreat value=3.1 limit=3 index=-1 cycle=10");
  ScenarioResult fail;
  fail.name = "proc \"quoted\"";
  fail.mode = Mode::kProcesses;
  fail.expect(false, "stop not applied");
  const std::string md = reportMarkdown({pass, fail});
  CHECK_THAT(md, Catch::Contains("| lockstep | 1 | 0 |"));
  CHECK_THAT(md, Catch::Contains("| processes | 0 | 1 |"));
  CHECK_THAT(md, Catch::Contains("| force_limit | lockstep |"));
  CHECK_THAT(md, Catch::Contains("1.25 (3)"));
  CHECK_THAT(md, Catch::Contains("contact_force"));
  CHECK_THAT(md, Catch::Contains("FAILED: stop not applied"));
  const std::string json = reportJson({pass, fail});
  CHECK_THAT(json, Catch::Contains("\"passed\": 1"));
  CHECK_THAT(json, Catch::Contains("\"failed\": 1"));
  CHECK_THAT(json, Catch::Contains("\"peak_force_n\": 1.25"));
  CHECK_THAT(json, Catch::Contains("proc \\\"quoted\\\""));
}
