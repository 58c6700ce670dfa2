#include "apps/control/control_loop.hpp"

#include "apps/control/control_core.hpp"

namespace ius::apps {

ControlLoop::ControlLoop(const board::Board& board, runtime::CycleTrigger& trigger,
                         runtime::SpscRing<runtime::Command>& commands,
                         runtime::CycleStatistics& stats, runtime::RingLogger& logger,
                         ipc::RobotStateWriter* state_writer, RobotIo* io, ControlCore* core)
    : trigger_(trigger),
      commands_(commands),
      stats_(stats),
      logger_(logger),
      state_writer_(state_writer),
      io_(io),
      core_(core) {
  // Without I/O the state stays at the board's posture: the loop still runs, publishes and logs.
  for (int i = 0; i < 7; ++i) state_.q[i] = board.gains.nullspace.posture[i];
  status_.io_attached.store(io_ != nullptr);
  if (core_ != nullptr) mode_ = core_->mode();
  status_.mode.store(static_cast<std::uint32_t>(mode_));
}

void ControlLoop::applyCommand(const runtime::Command& command) noexcept {
  // WIRING: hand the command to the controller's setpoint generator (hold -> joint impedance at
  // q, gravity -> gravity compensation, move_joints -> jerk-limited joint profile, approach /
  // contact / raster -> surface impedance setpoints, stop -> category-1 stop, reset -> clear).
  if (core_ != nullptr && !core_->apply(command)) return;  // not applicable now: mode kept
  mode_ = command.type;
  status_.mode.store(static_cast<std::uint32_t>(mode_), std::memory_order_relaxed);
  status_.last_command.store(command.sequence, std::memory_order_relaxed);
  runtime::LogRecord record;
  record.time_ns = runtime::monotonicNowNs();
  record.cycle = state_.cycle;
  record.kind = static_cast<std::uint32_t>(LogKind::kCommand);
  record.count = 2;
  record.values[0] = static_cast<double>(command.type);
  record.values[1] = static_cast<double>(command.sequence);
  logger_.log(record);
}

void ControlLoop::run() noexcept {
  runtime::CycleTick tick;
  while (trigger_.waitForCycle(tick)) {
    stats_.recordWake(tick.scheduled_ns, tick.woke_ns);
    if (tick.skipped > 0) stats_.recordSkipped(tick.skipped);

    runtime::Command command;
    while (commands_.tryPop(command)) applyCommand(command);

    state_.cycle = tick.cycle;
    state_.monotonic_ns = tick.woke_ns;
    // WIRING: io_->read(state_) from the CANopen master's TPDOs and the F/T driver; a false
    // return (stale/faulted input) goes to the safety monitor.
    const bool io_ok = io_ != nullptr && io_->read(state_);

    // WIRING: controller::controllerStep(model, data, input, output) with the mode set by the
    // commands; tau_ = output.tau. Without the controller attached the torque stays zero.
    if (core_ != nullptr && io_ != nullptr) {
      CoreInput in = coreInputFromIo(*io_, state_, io_ok, static_cast<std::int64_t>(tick.cycle));
      const std::uint64_t overruns = stats_.overruns();
      in.overrun = overruns != overruns_seen_;
      overruns_seen_ = overruns;
      CoreOutput out;
      core_->step(in, out);
      tau_ = out.tau;
      if (!out.torque_enabled) io_->disableTorque();
      state_.flags =
          (out.in_contact ? ipc::RobotStateSample::kInContact : 0u) |
          (out.safety != safety::SafetyState::kNormal ? ipc::RobotStateSample::kSafetyStop : 0u);
      status_.in_contact.store(out.in_contact, std::memory_order_relaxed);
      status_.safety_state.store(static_cast<std::uint32_t>(out.safety), std::memory_order_relaxed);
      status_.normal_force_n.store(out.normal_force_n, std::memory_order_relaxed);
    }
    state_.tau_command = tau_;
    state_.mode = static_cast<std::uint32_t>(mode_);

    if (io_ != nullptr) io_->sendTorque(tau_);
    const std::int64_t sent_ns = runtime::monotonicNowNs();
    stats_.recordStep(tick.woke_ns, sent_ns);

    if (state_writer_ != nullptr) state_writer_->publish(state_);
    runtime::LogRecord record;
    record.time_ns = tick.woke_ns;
    record.cycle = tick.cycle;
    record.kind = static_cast<std::uint32_t>(LogKind::kCycle);
    record.count = 14;
    record.values[0] = static_cast<double>(tick.woke_ns - tick.scheduled_ns) * 1e-3;  // us
    record.values[1] = static_cast<double>(sent_ns - tick.woke_ns) * 1e-3;            // us
    for (int i = 0; i < 7; ++i) record.values[2 + i] = state_.q[i];
    for (int i = 0; i < 5; ++i) record.values[9 + i] = tau_[i];
    logger_.log(record);
    status_.cycle.store(tick.cycle, std::memory_order_relaxed);
    trigger_.cycleDone(tick);
  }
}

}  // namespace ius::apps
