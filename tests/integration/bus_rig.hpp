#pragma once
// The in-process lockstep over the virtual CAN buses for the integration tests: the harness's
// rig (ius-sim's bus simulator with its drive and F/T emulators and plant, ius-control's
// CanRobotIo and control core, harness/harness_rig.hpp) with the operator's conveniences the
// tests use: a start-up that sends the reset, commands answered synchronously, runFor.
#include <memory>
#include <string>

#include "harness/harness_rig.hpp"

namespace ius::integration {

struct BusRigOptions {
  std::string control_faults;  // fault spec on every ius-control port
  double start_height_m = 0.005;
};

class BusRig {
 public:
  BusRig(const board::Board& board, const BusRigOptions& options);

  // Brings the masters up and, with `reset`, sends the operator's reset (the core starts
  // latched `restarted`); true when every drive is in Operation Enabled within max_ms.
  bool startup(int max_ms = 3000, bool reset = true);
  // An operator command as ControlLoop applies it: the result, after the cycles a deferred
  // one (reset) takes.
  runtime::CommandResult command(runtime::Command command);
  // A restarted ius-control: new CAN I/O and core on the same buses and plant.
  void restartControl() { rig_.restartControl(); }
  // The supervising client's heartbeat (on by default): off, the command age grows.
  void setClientAlive(bool alive) { rig_.setClientAlive(alive); }

  // One control period.
  void cycle() { rig_.cycle(); }
  void runFor(double seconds);

  const board::Board& board() const { return rig_.board(); }
  sim::BusSimulator& sim() { return rig_.sim(); }
  apps::CanRobotIo& io() { return rig_.io(); }
  core::ControlCore& core() { return rig_.core(); }
  const core::CoreOutput& output() const { return rig_.output(); }
  const ipc::RobotStateSample& state() const { return rig_.state(); }
  std::int64_t cycles() const { return rig_.cycles(); }
  double timeS() const { return rig_.timeS(); }
  // Joint error of the hold (truth vs the hold target), max over joints.
  double holdError() const { return rig_.holdError(); }
  // Contact force along the surface normal from the F/T as the monitor sees it (N).
  double normalForce() const { return rig_.output().normal_force_n; }
  // Does one cycle's control side (read, step, send) without the simulator (for alloc tests).
  void controlSide() { rig_.controlSide(); }

 private:
  harness::HarnessRig rig_;
};

}  // namespace ius::integration
