#pragma once
// The RobotLink over the simulator's gate (ius-sim --gate, orchestrator::SimGate): time passes
// only when advance() runs the gate, commands go through SimGate::command (applied at the first
// control cycle after the paused time), and a sample's time is its control cycle's simulated
// time (cycle / control rate). With this link a live scan is deterministic for a seed: every
// move starts, and every frame is stamped, at a known simulated time.
#include <memory>
#include <string>

#include "perception/live/robot_link.hpp"

namespace ius::orchestrator {
class SimGate;
}

namespace ius::perception {

class GatedRobotLink final : public RobotLink {
 public:
  // Attaches to the gate of `clock_name` and opens the robot-state channel; throws
  // RobotLinkError naming the clock or the channel. wall_timeout_s bounds every gate wait.
  GatedRobotLink(std::string socket_path, const std::string& state_shm,
                 const std::string& clock_name, double control_rate_hz,
                 double wall_timeout_s = 60.0, double poll_step_s = 0.01);
  ~GatedRobotLink() override;
  std::string command(const std::string& line) override;
  std::optional<ipc::RobotStateSample> latest() override;
  double sampleTime(const ipc::RobotStateSample& sample) const override;
  void advance(double dt_s) override;
  double pollStep() const override { return poll_step_s_; }
  // A gate wait blocks until the controller has caught up, so only a dead one is stale.
  double staleAfterWallS() const override { return wall_timeout_s_; }

  double simTime() const;

 private:
  std::string socket_path_;
  std::unique_ptr<ipc::RobotStateReader> reader_;
  std::unique_ptr<orchestrator::SimGate> gate_;
  double rate_hz_;
  double wall_timeout_s_;
  double poll_step_s_;
};

}  // namespace ius::perception
