#pragma once
// Closes the plant with a controller at the board's rate, in lockstep and deterministically:
// each cycle the controller callback sees the plant's (noisy) sensor readings, and the torque it
// returns reaches the joints `delay_cycles` cycles later (default one: read, compute, send; the
// drives apply it at the next sync). Every cycle is recorded in a trace.
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

#include "sim/plant/plant.hpp"

namespace ius::sim {

// What the controller reads at the start of a cycle.
struct LoopSample {
  std::int64_t cycle = 0;
  double time_s = 0.0;
  JointVector q = JointVector::Zero();
  JointVector qdot = JointVector::Zero();
  Vector6 wrench = Vector6::Zero();  // F/T, sensor frame (PlantState::wrench)
};

// What the controller returns: the torque, plus what it wants recorded.
struct LoopCommand {
  JointVector tau = JointVector::Zero();
  bool brake = false;  // torque off: the plant's holding brakes engage (same delay as tau)
  Vector6 rho = Vector6::Zero();
  Vector6 rho_desired = Vector6::Zero();
  double misalignment_rad = 0.0;  // probe axis vs -normal, as the controller sees it
  double monitored_force = 0.0;   // e.g. the normal force the safety monitor evaluated
  int status = 0;                 // free for the caller (e.g. safety state)
};

struct TraceRow {
  std::int64_t cycle = 0;
  double time_s = 0.0;                            // when the sample was read
  JointVector q = JointVector::Zero();            // truth at that time
  JointVector qdot = JointVector::Zero();         // truth
  JointVector tau = JointVector::Zero();          // the command the controller produced this cycle
  JointVector tau_applied = JointVector::Zero();  // what the joints got during this cycle
  bool braked = false;                            // the brakes held the joints this cycle
  Vector6 rho = Vector6::Zero();
  Vector6 rho_desired = Vector6::Zero();
  double misalignment_rad = 0.0;
  double monitored_force = 0.0;
  int status = 0;
  Eigen::Vector3d force = Eigen::Vector3d::Zero();      // true tissue force on the probe, world
  Vector6 wrench = Vector6::Zero();                     // measured F/T the controller saw
  Eigen::Vector3d tcp = Eigen::Vector3d::Zero();        // true TCP position, world
  Eigen::Vector3d tcp_axis = Eigen::Vector3d::UnitZ();  // true probe z axis, world
};

using ControllerCallback = std::function<void(const LoopSample&, LoopCommand&)>;

class LockstepLoop {
 public:
  // rate_hz: the controller rate (the board's control.rate_hz); its period must be a whole
  // number of plant timesteps. delay_cycles: 0 or more. Throws std::invalid_argument.
  LockstepLoop(Plant& plant, double rate_hz, ControllerCallback controller, int delay_cycles = 1);

  // Runs `cycles` control cycles, appending to the trace; a callback that returns false from
  // `stop` (checked after each cycle) ends the run early. Returns the cycles run.
  std::int64_t run(std::int64_t cycles, const std::function<bool(const TraceRow&)>& stop = {});
  std::int64_t runFor(double seconds, const std::function<bool(const TraceRow&)>& stop = {});

  double period() const { return period_s_; }
  std::int64_t cycle() const { return cycle_; }
  const std::vector<TraceRow>& trace() const { return trace_; }
  void clearTrace() { trace_.clear(); }

 private:
  Plant& plant_;
  double period_s_;
  ControllerCallback controller_;
  struct InFlight {
    JointVector tau = JointVector::Zero();
    bool brake = false;
  };
  std::vector<InFlight> pipeline_;  // commands in flight, oldest first (size delay_cycles)
  std::int64_t cycle_ = 0;
  std::vector<TraceRow> trace_;
};

}  // namespace ius::sim
