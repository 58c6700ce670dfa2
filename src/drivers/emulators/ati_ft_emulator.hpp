#pragma once
// An ATI Net F/T on CAN, device side: answers a short-data request (0x02 to the base id) with
// base+5 and base+6 carrying the current load in counts, a status word and a sample counter,
// and applies the bias command (0x04). The simulator sets the load in N and Nm.
#include <array>
#include <cstdint>

#include "drivers/can/can_port.hpp"

namespace ius::emulators {

struct FtEmulatorConfig {
  std::uint32_t base_id = 0;
  double counts_per_force = 1.0;
  double counts_per_torque = 1.0;
};

class AtiFtEmulator {
 public:
  AtiFtEmulator(can::Port& port, const FtEmulatorConfig& config);
  void poll(std::int64_t now_ns);
  // Fx Fy Fz (N), Tx Ty Tz (Nm) at the sensor.
  void setLoad(const std::array<double, 6>& wrench) { load_ = wrench; }
  void setSilent(bool silent) { silent_ = silent; }
  void setFrozenCounter(bool frozen) { frozen_ = frozen; }  // a stuck sensor repeats its counter
  // Sensor faults (the safety-limit harness): added to the load before it is digitised, so the
  // driver sees a spike, a drift, a bias jump or (past the range) a saturated reading.
  void setLoadOffset(const std::array<double, 6>& offset) { offset_ = offset; }
  const std::array<double, 6>& loadOffset() const { return offset_; }
  std::uint16_t sampleCounter() const { return counter_; }
  std::uint64_t requestsServed() const { return served_; }

 private:
  void reply();

  can::Port& port_;
  FtEmulatorConfig config_;
  std::array<double, 6> load_{};
  std::array<double, 6> offset_{};
  std::array<std::int32_t, 6> bias_{};
  std::uint16_t counter_ = 0;
  std::uint64_t served_ = 0;
  bool silent_ = false;
  bool frozen_ = false;
};

}  // namespace ius::emulators
