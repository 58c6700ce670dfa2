#pragma once
// The scripted run on the dome that the multi-process test and ius-demo share: reset (the
// controller starts latched) and hold the arm from hold_at_s (simulated), sample the held posture
// at hold_sample_at_s, then optionally command contact at contact_depth_m (negative: into the
// tissue) at contact_at_s, and let ius-sim run to the end of its duration.
#include <limits>
#include <optional>
#include <string>

#include "orchestrator/sim_session.hpp"

namespace ius::orchestrator {

struct HoldContactPlan {
  double hold_at_s = 0.5;
  double hold_sample_at_s = 2.9;
  std::optional<double> contact_depth_m;  // nullopt: hold only
  double contact_at_s = 3.0;
  // When to read the contact force from `status` (simulated s; negative: 1 s before the end,
  // before finish()'s category-1 stop relaxes the contact).
  double force_sample_at_s = -1.0;
};

struct HoldContactRun {
  SessionOutcome outcome;
  std::string reset_reply;
  std::string hold_reply;
  std::string contact_reply;  // empty without contact
  // max over the joints of |q(hold_sample_at_s) - ius-sim's start posture|; NaN if either is
  // missing (no state sample, or no sim_q_start figure).
  double hold_error_rad = std::numeric_limits<double>::quiet_NaN();
  // The normal force ius-control reported at force_sample_at_s, and that status line.
  double contact_force_n = std::numeric_limits<double>::quiet_NaN();
  std::string status_at_force_sample;
};

// Throws OrchestratorError as SimSession does (a process failing to start or ending early).
HoldContactRun runHoldThenContact(const SimSessionOptions& options, const HoldContactPlan& plan);

}  // namespace ius::orchestrator
