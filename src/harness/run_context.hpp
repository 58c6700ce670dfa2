#pragma once
// Where a harness run finds what it needs: the source tree (boards), a scratch folder for board
// variants, and the process binaries (processes mode).
#include <string>

namespace ius::harness {

struct RunContext {
  std::string source_dir;      // boards/... relative to it
  std::string scratch_dir;     // board variants and the like; created when needed
  std::string sim_binary;      // ius-sim (processes mode)
  std::string control_binary;  // ius-control (processes mode)
  bool verbose = false;        // print each step and event to stderr as it happens
};

}  // namespace ius::harness
