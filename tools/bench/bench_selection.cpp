#include "bench/bench_selection.hpp"

#include <algorithm>
#include <sstream>

namespace ius::bench {

Selection selectBenchmarks(const std::string& comma_separated_names,
                           const std::vector<std::string>& known_names) {
  Selection selection;
  if (comma_separated_names.empty()) {
    selection.selected.insert(known_names.begin(), known_names.end());
    return selection;
  }
  std::vector<std::string> unknown;
  std::stringstream names(comma_separated_names);
  for (std::string name; std::getline(names, name, ',');) {
    if (name.empty()) continue;
    if (std::find(known_names.begin(), known_names.end(), name) == known_names.end()) {
      unknown.push_back(name);
    } else {
      selection.selected.insert(name);
    }
  }
  if (!unknown.empty() || selection.selected.empty()) {
    std::string message = "--only: unknown benchmark";
    for (const auto& name : unknown) message += " '" + name + "'";
    if (unknown.empty()) message += " (no name given)";
    message += "; known:";
    for (const auto& name : known_names) message += " " + name;
    selection.error = message;
    selection.selected.clear();
  }
  return selection;
}

}  // namespace ius::bench
