#pragma once
// Which benchmarks `ius-bench --only` runs: exact names, comma-separated. An empty list selects
// all; an unknown name is an error that names it and lists the known ones (a typo must not
// silently run nothing, or run a different bench whose name happens to contain it).
#include <set>
#include <string>
#include <vector>

namespace ius::bench {

struct Selection {
  std::set<std::string> selected;
  std::string error;  // empty when every name was known
};

Selection selectBenchmarks(const std::string& comma_separated_names,
                           const std::vector<std::string>& known_names);

}  // namespace ius::bench
