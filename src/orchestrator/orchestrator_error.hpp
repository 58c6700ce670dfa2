#pragma once
// The one error type of the orchestrator: a process that cannot start, a socket that does not
// answer, a figure that is missing. The message names the binary, path or figure involved.
#include <stdexcept>

namespace ius::orchestrator {

struct OrchestratorError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace ius::orchestrator
