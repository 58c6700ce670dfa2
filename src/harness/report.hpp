#pragma once
// The harness report: one row per scenario (name, mode, figures, verdict) as Markdown for people
// and JSON for tools, plus the summary lines `make harness` ends with.
#include <string>
#include <vector>

#include "harness/scenario_result.hpp"

namespace ius::harness {

std::string reportMarkdown(const std::vector<ScenarioResult>& results);
std::string reportJson(const std::vector<ScenarioResult>& results);
// Writes <dir>/report.md and <dir>/report.json (creating dir). Throws std::runtime_error.
void writeReports(const std::vector<ScenarioResult>& results, const std::string& dir);

}  // namespace ius::harness
