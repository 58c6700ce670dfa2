#pragma once
// What one scenario run measured and how it was judged: the figures (named numbers with units),
// the safety events logged, the replies to its commands, and each failed expectation in words.
// The report writers turn a list of these into build/harness/report.{md,json}.
#include <string>
#include <vector>

#include "harness/scenario.hpp"

namespace ius::harness {

struct Figure {
  std::string name;
  double value = 0.0;
  std::string unit;
};

struct ScenarioResult {
  std::string name;
  std::string file;
  std::string description;
  Mode mode = Mode::kLockstep;
  std::vector<std::string> tags;
  std::vector<std::string> limits;
  std::vector<std::string> issue10_items;
  bool passed = false;
  std::vector<std::string> failures;  // empty when passed
  std::vector<Figure> figures;
  std::vector<std::string> events;   // "contact_force retreat value=3.2 limit=3 cycle=1234"
  std::vector<std::string> replies;  // "<at> <command> -> <reply>"
  std::vector<std::string> notes;    // e.g. the board loader's refusal
  double wall_s = 0.0;
  double simulated_s = 0.0;

  void figure(const std::string& figure_name, double value, const std::string& unit = "") {
    figures.push_back({figure_name, value, unit});
  }
  // Records a failed expectation unless `ok`.
  void expect(bool ok, const std::string& what) {
    if (!ok) failures.push_back(what);
  }
  const Figure* find(const std::string& figure_name) const {
    for (const Figure& f : figures) {
      if (f.name == figure_name) return &f;
    }
    return nullptr;
  }
};

// Carries the scenario's identity into a fresh result.
ScenarioResult resultFor(const Scenario& scenario);

}  // namespace ius::harness
