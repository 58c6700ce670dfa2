#include "apps/control/control_loop.hpp"

namespace ius::apps {

ControlLoop::ControlLoop(const board::Board& board, runtime::CycleTrigger& trigger,
                         OperatorLinks links, runtime::CycleStatistics& stats,
                         runtime::RingLogger& logger, ipc::RobotStateWriter* state_writer,
                         RobotIo* io, ControlCore* core)
    : trigger_(trigger),
      links_(links),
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

void ControlLoop::sendResult(const runtime::CommandResult& result) noexcept {
  if (links_.results != nullptr) links_.results->tryPush(result);  // the server drains it
  runtime::LogRecord record;
  record.time_ns = runtime::monotonicNowNs();
  record.cycle = state_.cycle;
  record.kind = static_cast<std::uint32_t>(LogKind::kCommand);
  record.count = 3;
  record.values[0] = static_cast<double>(result.type);
  record.values[1] = static_cast<double>(result.sequence);
  record.values[2] = static_cast<double>(result.refusal);
  logger_.log(record);
  if (result.refusal != runtime::Refusal::kNone) return;
  status_.last_command.store(result.sequence, std::memory_order_relaxed);
}

void ControlLoop::applyCommand(const runtime::Command& command) noexcept {
  if (core_ == nullptr || io_ == nullptr) {
    runtime::CommandResult refused;
    refused.sequence = command.sequence;
    refused.type = command.type;
    refused.refusal = runtime::Refusal::kDrivesDisabled;  // no robot I/O: nothing can apply it
    sendResult(refused);
    return;
  }
  const ApplyOutcome outcome = core_->apply(command);
  if (!outcome.pending) sendResult(outcome.result);
}

void ControlLoop::run() noexcept {
  runtime::CycleTick tick;
  while (trigger_.waitForCycle(tick)) {
    stats_.recordWake(tick.scheduled_ns, tick.woke_ns);
    if (tick.skipped > 0) stats_.recordSkipped(tick.skipped);

    // The stop first: no queue, flood or client stands between it and the core.
    std::uint64_t stop_request = stop_seen_;
    if (links_.stop != nullptr) stop_request = links_.stop->newestRequest();
    if (stop_request != stop_seen_ && core_ != nullptr) core_->requestStop();

    runtime::Command command;
    bool commanded = false;
    if (links_.commands != nullptr) {
      while (links_.commands->tryPop(command)) {
        applyCommand(command);
        commanded = true;
      }
    }

    state_.cycle = tick.cycle;
    state_.monotonic_ns = tick.woke_ns;
    const bool io_ok = io_ != nullptr && io_->read(state_);

    if (core_ != nullptr && io_ != nullptr) {
      CoreInput in = coreInputFromIo(*io_, state_, io_ok, static_cast<std::int64_t>(tick.cycle));
      const std::uint64_t overruns = stats_.overruns();
      in.overrun = overruns != overruns_seen_;
      overruns_seen_ = overruns;
      // The supervising client's last sign of life, on the I/O's clock (the monitor's).
      if (links_.client_activity != nullptr) {
        const std::uint64_t activity = links_.client_activity->load(std::memory_order_relaxed);
        commanded = commanded || activity != activity_seen_;
        activity_seen_ = activity;
      }
      if (commanded) command_stamp_s_ = in.time_s;
      in.command_stamp_s = command_stamp_s_;
      CoreOutput out;
      core_->step(in, out);
      tau_ = out.tau;
      core::applyRequestsToIo(out, *io_);
      if (out.request_tare) status_.tares.fetch_add(1, std::memory_order_release);
      runtime::CommandResult deferred;
      if (core_->takeDeferredResult(deferred)) sendResult(deferred);
      state_.flags =
          (out.in_contact ? ipc::RobotStateSample::kInContact : 0u) |
          (out.safety != safety::SafetyState::kNormal ? ipc::RobotStateSample::kSafetyStop : 0u);
      const model::Transform& tcp = core_->controllerData().tcp_pose;
      const Eigen::Quaterniond orientation(tcp.rotation);
      for (int k = 0; k < 3; ++k) state_.tcp_position[k] = tcp.translation[k];
      state_.tcp_orientation = {orientation.w(), orientation.x(), orientation.y(), orientation.z()};
      mode_ = core_->mode();
      status_.in_contact.store(out.in_contact, std::memory_order_relaxed);
      status_.safety_state.store(static_cast<std::uint32_t>(out.safety), std::memory_order_relaxed);
      status_.normal_force_n.store(out.normal_force_n, std::memory_order_relaxed);
      status_.restarted.store(core_->restarted(), std::memory_order_relaxed);
      status_.drives_enabled.store(in.drives_enabled, std::memory_order_relaxed);
      status_.torque_on.store(out.torque_enabled, std::memory_order_relaxed);
      status_.tare.store(static_cast<std::uint32_t>(core_->tare()), std::memory_order_relaxed);
    }
    // The stop is latched by the step that just ran: now it counts as applied.
    if (links_.stop != nullptr && stop_request != stop_seen_)
      links_.stop->markApplied(stop_request);
    stop_seen_ = stop_request;
    state_.tau_command = tau_;
    state_.mode = static_cast<std::uint32_t>(mode_);
    status_.mode.store(static_cast<std::uint32_t>(mode_), std::memory_order_relaxed);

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
  if (trigger_.lost()) {
    // No cycle source (a dead simulator, a dead clock): the drives' own SYNC-loss reaction
    // brakes them; say torque off in case the bus still carries it.
    if (io_ != nullptr) {
      io_->disableTorque();
      io_->sendTorque(std::array<double, 7>{});
    }
    status_.torque_on.store(false);
    status_.trigger_lost.store(true);
  }
}

}  // namespace ius::apps
