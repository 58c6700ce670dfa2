#pragma once
// Runs a lockstep scenario: the scenario's board (variant) in a HarnessRig, its timeline applied
// cycle by cycle (operator commands through ControlCore::apply / takeDeferredResult as
// ius-control's loop does, replies by runtime::describeCommandResult; faults at their
// boundary), then every expectation judged against the measured figures:
//   peak_force_n        the plant's true contact force, against contact_limit_n * factor
//   detect_cycles       first safety event after the first fault step
//   reaction_cycles     safety state leaves normal, after detection (limits: <= 2)
//   safe_cycles         torque off, brakes engaged or the retreat running, after detection
//   drift_mm            probe (true TCP) travel from detection to the end
//   end_in_tissue, end_braked, hold_error_rad, mesh_swapped/rejected, can_lost_counted,
//   rss_growth_kb (after warm-up), cycles, wall_s.
// A scenario whose board must be refused only loads it (and builds the core from it).
// Deterministic for a scenario (seeded faults, simulated time).
#include "harness/run_context.hpp"
#include "harness/scenario.hpp"
#include "harness/scenario_result.hpp"

namespace ius::harness {

ScenarioResult runLockstep(const Scenario& scenario, const RunContext& context);

}  // namespace ius::harness
