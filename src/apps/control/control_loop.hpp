#pragma once
// The RT cycle of ius-control: wake on the trigger, take the operator's stop (its own channel,
// first) and commands, read the robot, run the control core, send the torques, answer each
// command with what was applied, publish the state, log, record latency.
//
// Without a RobotIo and a ControlCore the loop runs the runtime alone (state = the board's
// posture, torque 0) so scheduling, statistics, commands, shm and the logger can be measured;
// motion commands are then refused (nothing could apply them).
//
// Telemetry (attachTelemetry): every N-th cycle a TelemetryRow, and every new safety-monitor
// event a SafetyEventRow, go to the TelemetryWriter's rings (no allocation; a full ring drops
// and counts). Events are found by diffing the monitor's fixed-size event log each cycle.
#include <array>
#include <atomic>
#include <cstdint>

#include "apps/control/telemetry_writer.hpp"
#include "board/board.hpp"
#include "control/core/control_core.hpp"
#include "control/core/robot_io.hpp"
#include "control/runtime/command.hpp"
#include "control/runtime/command_result.hpp"
#include "control/runtime/cycle_statistics.hpp"
#include "control/runtime/cycle_trigger.hpp"
#include "control/runtime/ring_logger.hpp"
#include "control/runtime/spsc_ring.hpp"
#include "control/runtime/stop_channel.hpp"
#include "ipc/robot_state_channel.hpp"

namespace ius::apps {

using core::ApplyOutcome;
using core::ControlCore;
using core::CoreInput;
using core::CoreOutput;
using core::RobotIo;

enum class LogKind : std::uint32_t { kCycle = 1, kCommand = 2 };

struct ControlLoopStatus {  // written by the RT loop, read by the command server's "status"
  std::atomic<std::uint64_t> cycle{0};
  std::atomic<bool> restarted{true};        // latched until the first successful reset
  std::atomic<bool> drives_enabled{false};  // the drives' real CiA 402 state, as last read
  std::atomic<bool> torque_on{false};       // the loop is commanding torque
  std::atomic<std::uint32_t> tare{0};       // TareState
  std::atomic<std::uint64_t> tares{0};      // tares taken (the main stores a verified one)
  std::atomic<bool> trigger_lost{false};    // the cycle source stopped: the loop has ended
  std::atomic<std::uint32_t> mode{0};       // runtime::CommandType of the active command
  std::atomic<std::uint64_t> last_command{0};
  std::atomic<bool> in_contact{false};
  std::atomic<bool> io_attached{false};
  std::atomic<std::uint32_t> safety_state{0};  // safety::SafetyState
  std::atomic<double> normal_force_n{0.0};
  std::atomic<std::uint64_t> results_sent{0};       // command results the loop has answered
  std::atomic<std::uint64_t> pending_waypoints{0};  // setpoint waypoints left (+1 while moving)
};

// The operator's side of the loop: commands in, results out, the stop path, the supervising
// client's sign of life (a counter bumped on every command or status line).
struct OperatorLinks {
  runtime::SpscRing<runtime::Command>* commands = nullptr;
  runtime::SpscRing<runtime::CommandResult>* results = nullptr;  // nullptr: results dropped
  runtime::StopChannel* stop = nullptr;
  const std::atomic<std::uint64_t>* client_activity = nullptr;
};

class ControlLoop {
 public:
  ControlLoop(const board::Board& board, runtime::CycleTrigger& trigger, OperatorLinks links,
              runtime::CycleStatistics& stats, runtime::RingLogger& logger,
              ipc::RobotStateWriter* state_writer, RobotIo* io, ControlCore* core = nullptr);
  // RT thread body: runs until the trigger stops.
  void run() noexcept;
  // Not RT, before run(): telemetry rows every `every_cycles` cycles (>= 1) and the safety
  // events into `writer`. t_s counts from `time_origin_ns` on the trigger's clock (-1: the
  // loop's first cycle).
  void attachTelemetry(TelemetryWriter* writer, std::uint32_t every_cycles,
                       std::int64_t time_origin_ns = -1);
  const ControlLoopStatus& status() const { return status_; }

 private:
  void applyCommand(const runtime::Command& command) noexcept;
  void sendResult(const runtime::CommandResult& result) noexcept;
  void recordTelemetry(const runtime::CycleTick& tick, const CoreOutput& out) noexcept;

  runtime::CycleTrigger& trigger_;
  OperatorLinks links_;
  std::uint64_t stop_seen_ = 0;
  std::uint64_t activity_seen_ = 0;
  double command_stamp_s_ = 0.0;
  runtime::CycleStatistics& stats_;
  runtime::RingLogger& logger_;
  ipc::RobotStateWriter* state_writer_;
  RobotIo* io_;
  ControlCore* core_;
  std::uint64_t overruns_seen_ = 0;
  ipc::RobotStateSample state_;
  std::array<double, 7> tau_{};
  runtime::CommandType mode_ = runtime::CommandType::kGravity;
  ControlLoopStatus status_;
  TelemetryWriter* telemetry_ = nullptr;
  std::uint32_t telemetry_every_ = 1;
  std::int64_t time_origin_ns_ = -1;
  std::size_t events_seen_ = 0;  // the event log's size + dropped at the last cycle
};

}  // namespace ius::apps
