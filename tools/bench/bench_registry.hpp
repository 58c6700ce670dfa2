#pragma once
// Benchmarks register themselves; `ius-bench` runs them in one process and prints one
// `name value unit` line per figure, so figures and their peers come from the same run.
#include <string>
#include <string_view>
#include <vector>

#include "board/board.hpp"

namespace ius::bench {

struct Context {
  const board::Board& board;
};

using BenchFunction = void (*)(const Context&);

struct Registrar {
  Registrar(const char* name, BenchFunction function);
};

// Prints `name value unit` on stdout (the contract the issues name).
void report(std::string_view name, double value, std::string_view unit);

// Order statistics of a sample, in its own units. The sample is sorted in place.
double median(std::vector<double>& samples);
double percentile(std::vector<double>& samples, double fraction);

// Keeps the optimiser from discarding a computed value.
template <typename T>
inline void doNotOptimize(const T& value) {
  asm volatile("" : : "r,m"(value) : "memory");
}

}  // namespace ius::bench

#define IUS_BENCH(function_name)                                     \
  static void function_name(const ::ius::bench::Context&);           \
  static const ::ius::bench::Registrar function_name##_registrar{    \
      #function_name, function_name};                                \
  static void function_name(const ::ius::bench::Context& context)
