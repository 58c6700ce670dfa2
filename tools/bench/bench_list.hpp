#pragma once
#include <vector>

#include "bench/bench_registry.hpp"

namespace ius::bench {

struct Entry {
  const char* name;
  BenchFunction function;
};

std::vector<Entry>& registry();

}  // namespace ius::bench
