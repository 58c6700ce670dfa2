#include "apps/control/control_loop.hpp"

#include <cmath>
#include <limits>

namespace ius::apps {

namespace {

bool isSurfaceMode(runtime::CommandType mode) {
  return mode == runtime::CommandType::kApproach || mode == runtime::CommandType::kContact ||
         mode == runtime::CommandType::kRaster;
}

// Waypoints the setpoint generator has left, +1 while it moves: the core's own count where it
// has one, else from its generator (queued + 1 unless idle).
template <typename Core>
std::uint64_t pendingWaypointsOf(const Core& core) noexcept {
  if constexpr (requires { core.pendingWaypoints(); }) {
    return static_cast<std::uint64_t>(core.pendingWaypoints());
  } else {
    const auto& setpoints = core.setpoints();
    return setpoints.idle() ? 0u : static_cast<std::uint64_t>(setpoints.queued()) + 1u;
  }
}

}  // namespace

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
  status_.results_sent.fetch_add(1, std::memory_order_release);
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

void ControlLoop::attachTelemetry(TelemetryWriter* writer, std::uint32_t every_cycles,
                                  std::int64_t time_origin_ns) {
  telemetry_ = writer;
  telemetry_every_ = every_cycles < 1 ? 1 : every_cycles;
  time_origin_ns_ = time_origin_ns;
  if (core_ != nullptr) {
    const safety::EventLog& log = core_->safetyData().log;
    events_seen_ = log.size() + log.dropped();
  }
}

void ControlLoop::recordTelemetry(const runtime::CycleTick& tick, const CoreOutput& out) noexcept {
  if (time_origin_ns_ < 0) time_origin_ns_ = tick.time_ns;
  // Divided (correctly rounded), not multiplied by 1e-9: 0.501 s is written as 0.501.
  const std::int64_t since_origin_ns = tick.time_ns - time_origin_ns_;
  const double t_s = static_cast<double>(since_origin_ns) / 1e9;
  if (core_ != nullptr) {
    // New monitor events since the last cycle (the log keeps the newest; a clear restarts it).
    const safety::EventLog& log = core_->safetyData().log;
    const std::size_t total = log.size() + log.dropped();
    if (total < events_seen_) events_seen_ = 0;
    std::size_t fresh = total - events_seen_;
    if (fresh > log.size()) fresh = log.size();
    for (std::size_t i = log.size() - fresh; i < log.size(); ++i) {
      const safety::Event& event = log[i];
      SafetyEventRow row;
      row.cycle = event.cycle;
      const std::int64_t cycles_ago = static_cast<std::int64_t>(tick.cycle) - event.cycle;
      row.t_s = static_cast<double>(since_origin_ns - cycles_ago * trigger_.periodNs()) / 1e9;
      row.watch = event.watch;
      row.action = event.reaction;
      row.value = event.value;
      row.limit = event.limit;
      telemetry_->pushEvent(row);
    }
    events_seen_ = total;
  }
  if (tick.cycle % telemetry_every_ != 0) return;
  TelemetryRow row;
  row.t_s = t_s;
  row.cycle = tick.cycle;
  row.mode = static_cast<std::uint8_t>(mode_);
  row.restarted = core_ == nullptr || core_->restarted();
  row.safety = static_cast<std::uint8_t>(out.safety);
  row.in_contact = out.in_contact;
  row.force_n = out.normal_force_n;
  for (int i = 0; i < 7; ++i) {
    row.q[i] = state_.q[i];
    row.tau[i] = tau_[i];
  }
  for (int k = 0; k < 6; ++k) row.wrench[k] = state_.wrench[k];
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  row.rho.fill(kNaN);
  row.rho_d.fill(kNaN);
  if (core_ != nullptr && !core_->restarted() && isSurfaceMode(mode_)) {
    const controller::SurfaceCoordinates& c = core_->controllerData().coordinates;
    row.rho = {c.rho[0], c.rho[1], c.rho[2], c.axis_misalignment_rad * 180.0 / M_PI};
    const auto& p = core_->setpoint().position;
    row.rho_d = {p[0], p[1], p[2], p[3]};
  }
  for (int k = 0; k < 3; ++k) row.tcp_position[k] = state_.tcp_position[k];
  for (int k = 0; k < 4; ++k) row.tcp_orientation[k] = state_.tcp_orientation[k];
  telemetry_->pushRow(row);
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
    CoreOutput out;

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
      status_.pending_waypoints.store(pendingWaypointsOf(*core_), std::memory_order_relaxed);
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
    if (telemetry_ != nullptr) recordTelemetry(tick, out);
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
