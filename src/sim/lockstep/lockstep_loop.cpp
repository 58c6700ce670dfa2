#include "sim/lockstep/lockstep_loop.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ius::sim {

LockstepLoop::LockstepLoop(Plant& plant, double rate_hz, ControllerCallback controller,
                           int delay_cycles)
    : plant_(plant), period_s_(0.0), controller_(std::move(controller)) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw std::invalid_argument("LockstepLoop: rate_hz = " + std::to_string(rate_hz) +
                                ": expected > 0");
  }
  period_s_ = 1.0 / rate_hz;
  const double substeps = period_s_ / plant.timestep();
  if (std::abs(substeps - std::round(substeps)) > 1e-6 || std::round(substeps) < 1) {
    throw std::invalid_argument("LockstepLoop: period " + std::to_string(period_s_) +
                                " s is not a whole number of plant timesteps (" +
                                std::to_string(plant.timestep()) + " s)");
  }
  if (delay_cycles < 0) {
    throw std::invalid_argument("LockstepLoop: delay_cycles = " + std::to_string(delay_cycles) +
                                ": expected >= 0");
  }
  if (!controller_) throw std::invalid_argument("LockstepLoop: no controller callback");
  pipeline_.assign(static_cast<std::size_t>(delay_cycles), InFlight{});
}

std::int64_t LockstepLoop::run(std::int64_t cycles,
                               const std::function<bool(const TraceRow&)>& stop) {
  // Reserve only past the capacity, and at least doubling it: a caller stepping run(1) in a loop
  // would otherwise reallocate (and copy the whole trace) on every call.
  const std::size_t wanted =
      trace_.size() + static_cast<std::size_t>(std::max<std::int64_t>(cycles, 0));
  if (wanted > trace_.capacity()) trace_.reserve(std::max(wanted, 2 * trace_.capacity()));
  std::int64_t done = 0;
  for (; done < cycles; ++done) {
    const PlantState& state = plant_.state();
    LoopSample sample;
    sample.cycle = cycle_;
    sample.time_s = state.time_s;
    sample.q = state.q;
    sample.qdot = state.qdot;
    sample.wrench = state.wrench;

    TraceRow row;
    row.cycle = cycle_;
    row.time_s = state.time_s;
    row.q = state.q_true;
    row.qdot = state.qdot_true;
    row.force = state.contact.force;
    row.wrench = state.wrench;
    row.tcp = state.probe_tcp.translation();
    row.tcp_axis = state.probe_tcp.linear().col(2);

    LoopCommand command;
    controller_(sample, command);

    // The torque that reaches the joints this cycle: the oldest one in flight.
    InFlight applied{command.tau, command.brake};
    if (!pipeline_.empty()) {
      applied = pipeline_.front();
      pipeline_.erase(pipeline_.begin());
      pipeline_.push_back(InFlight{command.tau, command.brake});
    }
    plant_.setBrakes(applied.brake);
    plant_.setTorque(applied.tau);
    plant_.step(period_s_);

    row.tau = command.tau;
    row.tau_applied = plant_.state().tau_applied;
    row.braked = applied.brake;
    row.rho = command.rho;
    row.rho_desired = command.rho_desired;
    row.misalignment_rad = command.misalignment_rad;
    row.monitored_force = command.monitored_force;
    row.status = command.status;
    trace_.push_back(row);
    ++cycle_;
    if (stop && stop(trace_.back())) {
      ++done;
      break;
    }
  }
  return done;
}

std::int64_t LockstepLoop::runFor(double seconds,
                                  const std::function<bool(const TraceRow&)>& stop) {
  return run(static_cast<std::int64_t>(std::llround(seconds / period_s_)), stop);
}

}  // namespace ius::sim
