#pragma once
// Runs a processes scenario: ius-sim and ius-control as separate processes over the virtual
// buses (orchestrator::SimSession, or both started by hand in reversed order), the timeline's
// operator commands sent through the command socket at simulated times, and faults from
// outside: signals and kill -9 of either process, restarts, a silent supervisor, hostile socket
// clients (malformed and out-of-range lines, a flood, a reader that never reads, idle
// connections) and a corrupted mesh region in shared memory. Judged on the replies, the last
// status line, ius-control's exit and its printed safety events, and ius-sim's figures
// (sim_brakes). Figures: stop_latency_s (a stop through a flood or a slow reader),
// control_exit_s (from the signal), sim_brakes, wall_s.
#include "harness/run_context.hpp"
#include "harness/scenario.hpp"
#include "harness/scenario_result.hpp"

namespace ius::harness {

ScenarioResult runProcesses(const Scenario& scenario, const RunContext& context);

}  // namespace ius::harness
