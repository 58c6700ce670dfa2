#pragma once
// The robot as the control core sees it, whatever carries it: the CANopen master and the F/T
// driver on the buses (CanRobotIo), or the simulator's bus emulators in lockstep tests.
#include <array>

#include "ipc/robot_state_channel.hpp"

namespace ius::core {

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
  virtual bool ftExpected() const noexcept { return false; }   // the board has an F/T sensor
  virtual bool ftValid() const noexcept { return false; }      // fresh and within range
  virtual bool ftSaturated() const noexcept { return false; }  // at the sensor's range
  // RT: every drive reports Operation Enabled (CiA 402 statusword), as last read.
  virtual bool drivesEnabled() const noexcept { return false; }
  // RT: torque off (the end of a category-1 stop, a category-0 stop, a restarted controller).
  virtual void disableTorque() noexcept {}
  // RT: bring every drive back to Operation Enabled (fault reset, shutdown, switch on, enable
  // operation), after an operator reset. drivesEnabled() tells when it took.
  virtual void enableTorque() noexcept {}
  // RT: the current F/T reading becomes zero (the caller has verified the moment).
  virtual void tareFt() noexcept {}
};

}  // namespace ius::core
