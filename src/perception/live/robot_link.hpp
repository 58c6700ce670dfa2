#pragma once
// How perception talks to ius-control and lets time pass: the command socket (one line, one
// reply), the robot-state channel (the newest sample) and the clock. Two implementations share
// the motion code (ArmMotion) and the scan (runLiveScan), so neither knows which runs:
//   - FreeRunningLink: the wall clock (a real board, or a free-running simulator): advance()
//     sleeps; sample times are the RT loop's CLOCK_MONOTONIC wake-ups (a V4L2 frame's clock);
//   - GatedRobotLink (gated_robot_link.hpp): the simulator's gate: advance() moves simulated
//     time on, and sample times are the control cycles' simulated times (cycle / rate), so a
//     run is deterministic for a seed.
// Every failure to reach ius-control throws RobotLinkError naming the socket or channel.
#include <memory>
#include <optional>
#include <string>

#include "ipc/robot_state_channel.hpp"

namespace ius::perception {

class RobotLink {
 public:
  virtual ~RobotLink() = default;
  // One line to ius-control's command socket; its reply line (without the newline).
  virtual std::string command(const std::string& line) = 0;
  // The newest robot-state sample, or nullopt if none was published yet.
  virtual std::optional<ipc::RobotStateSample> latest() = 0;
  // A sample's time in this link's time base (s); frames are stamped in the same base.
  virtual double sampleTime(const ipc::RobotStateSample& sample) const = 0;
  // Lets dt_s pass (wall sleep, or simulated time through the gate).
  virtual void advance(double dt_s) = 0;
  // The poll step the motion code uses between two reads of the channel (s).
  virtual double pollStep() const = 0;
  // Wall seconds without a new sample after which the channel counts as lost.
  virtual double staleAfterWallS() const { return 2.0; }
};

class FreeRunningLink final : public RobotLink {
 public:
  // Opens the robot-state channel now (throws RobotLinkError if it is not there).
  FreeRunningLink(std::string socket_path, const std::string& state_shm,
                  double command_timeout_s = 5.0, double poll_step_s = 0.002);
  ~FreeRunningLink() override;
  std::string command(const std::string& line) override;
  std::optional<ipc::RobotStateSample> latest() override;
  double sampleTime(const ipc::RobotStateSample& sample) const override;
  void advance(double dt_s) override;
  double pollStep() const override { return poll_step_s_; }

 private:
  std::string socket_path_;
  std::unique_ptr<ipc::RobotStateReader> reader_;
  double command_timeout_s_;
  double poll_step_s_;
};

// Opens the robot-state channel, naming it in the RobotLinkError.
std::unique_ptr<ipc::RobotStateReader> openStateChannel(const std::string& state_shm);

}  // namespace ius::perception
