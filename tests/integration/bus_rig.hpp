#pragma once
// Both sides of the CAN system in one process, on one simulated clock: ius-sim's BusSimulator
// (plant, drive and F/T emulators) and ius-control's CanRobotIo + ControlCore, over the board's
// virtual buses (named with a per-rig prefix). Each control period: read -> control -> send,
// then the simulator runs the bus and the plant for one period.
#include <memory>
#include <string>

#include "apps/control/can_robot_io.hpp"
#include "board/board.hpp"
#include "control/core/control_core.hpp"
#include "control/runtime/command_result.hpp"
#include "control/surface/surface_slot.hpp"
#include "drivers/can/clock.hpp"
#include "sim/bus_sim/bus_simulator.hpp"
#include "sim/bus_sim/phantom_scene.hpp"
#include "sim/plant/mesh_tissue.hpp"

namespace ius::integration {

struct BusRigOptions {
  std::string control_faults;  // fault spec on every ius-control port
  double start_height_m = 0.005;
};

class BusRig {
 public:
  BusRig(const board::Board& board, const BusRigOptions& options);
  ~BusRig();

  // Brings the masters up and, with `reset`, sends the operator's reset (the core starts
  // latched `restarted`); true when every drive is in Operation Enabled within max_ms.
  bool startup(int max_ms = 3000, bool reset = true);
  // An operator command as ControlLoop applies it: the result, after the cycles a deferred
  // one (reset) takes.
  runtime::CommandResult command(runtime::Command command);
  // A restarted ius-control: new CAN I/O and core on the same buses and plant.
  void restartControl();
  // The supervising client's heartbeat (on by default): off, the command age grows.
  void setClientAlive(bool alive) { client_alive_ = alive; }
  // One control period.
  void cycle();
  void runFor(double seconds);

  const board::Board& board() const { return board_; }
  sim::BusSimulator& sim() { return *sim_; }
  apps::CanRobotIo& io() { return *io_; }
  core::ControlCore& core() { return *core_; }
  const core::CoreOutput& output() const { return output_; }
  const ipc::RobotStateSample& state() const { return state_; }
  std::int64_t cycles() const { return cycle_; }
  double timeS() const { return static_cast<double>(clock_.nowNs()) * 1e-9; }
  // Joint error of the hold (truth vs the hold target), max over joints.
  double holdError() const;
  // Contact force along the surface normal from the F/T as the monitor sees it (N).
  double normalForce() const { return output_.normal_force_n; }
  // Does one cycle's control side (read, step, send) without the simulator (for alloc tests).
  void controlSide();

 private:
  board::Board board_;
  std::string prefix_;
  can::ManualClock clock_{can::kNsPerS};
  sim::PhantomScene scene_;
  std::shared_ptr<const surface::SurfaceModel> surface_;        // the controller's
  std::shared_ptr<const surface::SurfaceModel> truth_surface_;  // the tissue's exact mesh
  std::unique_ptr<sim::MeshTissue> tissue_;
  std::unique_ptr<sim::BusSimulator> sim_;
  std::unique_ptr<apps::CanRobotIo> io_;
  surface::SurfaceSlot slot_;
  std::unique_ptr<core::ControlCore> core_;
  ipc::RobotStateSample state_;
  core::CoreOutput output_;
  std::int64_t period_ns_ = 1000000;
  std::int64_t cycle_ = 0;
  std::uint64_t sequence_ = 0;
  bool client_alive_ = true;
  double command_stamp_s_ = 0.0;
  bool deferred_ready_ = false;
  runtime::CommandResult deferred_;
  BusRigOptions options_;
};

}  // namespace ius::integration
