#include "orchestrator/hold_contact_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace ius::orchestrator {

HoldContactRun runHoldThenContact(const SimSessionOptions& options, const HoldContactPlan& plan) {
  HoldContactRun run;
  SimSession session(options);
  session.waitUntilSimTime(plan.hold_at_s);
  // ius-control starts latched (`restarted`, drives disabled): the operator's reset enables
  // the drives; then hold.
  run.reset_reply = session.sendCommand("reset");
  run.hold_reply = session.sendCommand("hold");
  session.waitUntilSimTime(plan.hold_sample_at_s);
  const auto held = session.robotState();
  if (plan.contact_depth_m) {
    session.waitUntilSimTime(plan.contact_at_s);
    char line[64];
    std::snprintf(line, sizeof(line), "contact %g", *plan.contact_depth_m);
    run.contact_reply = session.sendCommand(line);
  }
  const double force_at =
      plan.force_sample_at_s >= 0.0 ? plan.force_sample_at_s : options.duration_s - 1.0;
  session.waitUntilSimTime(force_at);
  run.status_at_force_sample = session.sendCommand("status");
  const std::size_t key = run.status_at_force_sample.find(" force=");
  if (key != std::string::npos) {
    run.contact_force_n = std::atof(run.status_at_force_sample.c_str() + key + 7);
  }
  run.outcome = session.finish();

  if (held && run.outcome.sim.has("sim_q_start")) {
    const auto q_start = run.outcome.sim.numbers("sim_q_start");
    if (q_start.size() == held->q.size()) {
      run.hold_error_rad = 0.0;
      for (std::size_t i = 0; i < q_start.size(); ++i) {
        run.hold_error_rad = std::max(run.hold_error_rad, std::abs(held->q[i] - q_start[i]));
      }
    }
  }
  return run;
}

}  // namespace ius::orchestrator
