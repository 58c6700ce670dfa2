#pragma once
// The figures a process prints when it ends, one "name value [unit]" line each (e.g.
// "overruns 0 count", "safety_state normal", "sim_q_start 0.1 0.2 ..."). Lines without a value
// (like "ready") are not figures. A name printed twice keeps its first line.
#include <map>
#include <string>
#include <vector>

namespace ius::orchestrator {

class Figures {
 public:
  // `source` names where the text came from (e.g. "ius-control stdout") in error messages.
  static Figures parse(const std::string& text, const std::string& source);

  bool has(const std::string& name) const { return lines_.count(name) != 0; }
  bool empty() const { return lines_.empty(); }
  // Everything after the name. Throws OrchestratorError naming the figure and the source.
  const std::string& text(const std::string& name) const;
  // The value (the first word after the name) as a number. Throws if missing or not a number.
  double number(const std::string& name) const;
  // Every word after the name as a number (a vector figure such as a joint posture).
  std::vector<double> numbers(const std::string& name) const;
  // The word after the value ("" if none).
  std::string unit(const std::string& name) const;

 private:
  std::string source_;
  std::map<std::string, std::string> lines_;
};

}  // namespace ius::orchestrator
