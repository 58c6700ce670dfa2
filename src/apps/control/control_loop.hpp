#pragma once
// The RT cycle of ius-control: wake on the trigger, take operator commands, read the robot,
// run the controller, send the torques, publish the state, log, record latency.
//
// WIRING POINTS (marked "WIRING:" in control_loop.cpp) for the parts other engineers own:
//   - RobotIo: the CANopen master (drives, CST torque) and the F/T driver; until it is attached
//     the loop runs with no I/O (state = the board's posture, torque 0) so the runtime itself
//     (scheduling, statistics, commands, shm, logger) can run and be measured;
//   - the controller step (controller::controllerStep with the mode the commands select);
//   - the surface slot the mesh ingest hands meshes to.
#include <array>
#include <atomic>
#include <cstdint>

#include "board/board.hpp"
#include "control/runtime/command.hpp"
#include "control/runtime/cycle_statistics.hpp"
#include "control/runtime/cycle_trigger.hpp"
#include "control/runtime/ring_logger.hpp"
#include "control/runtime/spsc_ring.hpp"
#include "ipc/robot_state_channel.hpp"

namespace ius::apps {

// What the RT loop reads from and writes to the robot each cycle. Implemented by the CAN side
// (canopen master + F/T driver) and, in lockstep tests, by the simulator's bus emulators.
class RobotIo {
 public:
  virtual ~RobotIo() = default;
  // RT: latest joint positions/velocities/torques and wrench; false if stale or faulted.
  virtual bool read(ipc::RobotStateSample& state) noexcept = 0;
  // RT: queue the joint torques for this cycle (sent with the next SYNC).
  virtual void sendTorque(const std::array<double, 7>& tau) noexcept = 0;
  // RT: the I/O's clock (s) and when the joints / the F/T were last received on it.
  virtual double nowS() const noexcept { return 0.0; }
  virtual double jointsStampS() const noexcept { return 0.0; }  // the oldest joint's
  virtual double jointsNewestStampS() const noexcept { return jointsStampS(); }
  virtual double ftStampS() const noexcept { return 0.0; }
  virtual bool ftValid() const noexcept { return false; }
  // RT: torque off (the end of a category-1 stop, a category-0 stop).
  virtual void disableTorque() noexcept {}
};

class ControlCore;
struct CoreOutput;

enum class LogKind : std::uint32_t { kCycle = 1, kCommand = 2 };

struct ControlLoopStatus {  // written by the RT loop, read by the command server's "status"
  std::atomic<std::uint64_t> cycle{0};
  std::atomic<std::uint32_t> mode{0};  // runtime::CommandType of the active command
  std::atomic<std::uint64_t> last_command{0};
  std::atomic<bool> in_contact{false};
  std::atomic<bool> io_attached{false};
  std::atomic<std::uint32_t> safety_state{0};  // safety::SafetyState
  std::atomic<double> normal_force_n{0.0};
};

class ControlLoop {
 public:
  ControlLoop(const board::Board& board, runtime::CycleTrigger& trigger,
              runtime::SpscRing<runtime::Command>& commands, runtime::CycleStatistics& stats,
              runtime::RingLogger& logger, ipc::RobotStateWriter* state_writer, RobotIo* io,
              ControlCore* core = nullptr);
  // RT thread body: runs until the trigger stops.
  void run() noexcept;
  const ControlLoopStatus& status() const { return status_; }

 private:
  void applyCommand(const runtime::Command& command) noexcept;

  runtime::CycleTrigger& trigger_;
  runtime::SpscRing<runtime::Command>& commands_;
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
};

}  // namespace ius::apps
