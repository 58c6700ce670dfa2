#pragma once
// The device side of the board's CAN buses around the plant: one CiA 402 drive emulator per
// drive and an ATI F/T emulator, each on its own port of the board's (virtual) buses, all on one
// simulated clock. advance() moves the clock in small sub-steps, polling every emulator at each
// (the bus needs a poll every 25-50 us), and steps the plant at its timestep: the joints get
// the torque the drives apply, the drives report the plant's joints in counts (board units:
// gear ratio, encoder counts, rated torque, direction) and the F/T emulator its wrench.
// While any drive is not in Operation Enabled its holding brake is engaged, and the plant's
// brakes hold all joints. Each drive watches its master as a real one does (SYNC within
// sync_loss_periods control periods, the controller's heartbeat if configured) and on a loss
// removes its torque and engages its brake by itself (Cia402DriveEmulator). Each emulated drive
// reports the identity (vendor id, product code) the board expects on its node.
// Recording (candump_dir): one candump log per bus, `<dir>/<bus>.log`, from a RecordingPort on
// the first device port of each bus (it receives everything the others send, and sends its
// own), in simulated time, as the controller's logs are.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "board/board.hpp"
#include "drivers/can/can_port.hpp"
#include "drivers/can/clock.hpp"
#include "drivers/can/recording_port.hpp"
#include "drivers/canopen/drive_units.hpp"
#include "drivers/emulators/ati_ft_emulator.hpp"
#include "drivers/emulators/cia402_drive_emulator.hpp"
#include "sim/plant/plant.hpp"

namespace ius::sim {

struct BusSimOptions {
  // Prepended to each virtual bus's interface name, so that runs (tests) do not share buses.
  std::string bus_prefix;
  std::int64_t poll_period_ns = 25'000;
  PlantOptions plant;
  JointVector start_q = JointVector::Zero();
  TissueSurface* tissue = nullptr;  // not owned
  // A drive with operation enabled that sees no SYNC for this many control periods faults
  // (torque off, brake, EMCY). 20: as libfranka stops after 20 lost packets.
  int sync_loss_periods = 20;
  // Heartbeat consumer of every drive (0x1016:01): the controller's node id and time (ms);
  // 0: not configured.
  int controller_heartbeat_node = 0;
  int controller_heartbeat_ms = 0;
  std::string candump_dir;  // non-empty: record every bus there
};

// Names a virtual bus of the board: prefix + interface.
std::string virtualBusName(const board::Bus& bus, const std::string& prefix);

class BusSimulator {
 public:
  using SetTime = std::function<void(std::int64_t)>;
  // `clock` is what every port runs on; `set_time` moves it (the simulator owns time). Opens
  // the buses (creating them) and the plant. Throws std::runtime_error / PlantError.
  BusSimulator(const board::Board& board, const can::Clock& clock, SetTime set_time,
               const BusSimOptions& options);
  ~BusSimulator();

  // Advances simulated time by `duration_ns` from now.
  void advance(std::int64_t duration_ns);

  Plant& plant() { return *plant_; }
  const Plant& plant() const { return *plant_; }
  int driveCount() const { return static_cast<int>(drives_.size()); }
  emulators::Cia402DriveEmulator& drive(int i) { return *drives_[i].emulator; }
  emulators::AtiFtEmulator* ft() { return ft_.get(); }
  bool allEnabled() const;
  // Simulated time at which the plant's brakes last went from released to engaged; -1 if they
  // have not been released and engaged again since the start.
  std::int64_t brakesEngagedAtNs() const { return brakes_engaged_at_ns_; }
  std::int64_t nowNs() const { return clock_.nowNs(); }
  const can::CandumpRecorder* recorder() const { return recorder_.get(); }

 private:
  struct DriveSlot {
    std::unique_ptr<can::Port> port;
    std::unique_ptr<can::RecordingPort> recording;
    std::unique_ptr<emulators::Cia402DriveEmulator> emulator;
    canopen::DriveUnits units;
  };
  void pollAll(std::int64_t now);
  void stepPlant();
  void publishFeedback();
  // The port the emulator on `bus` talks through: recorded when it is the bus's first.
  can::Port* recorded(const std::string& bus, can::Port& port,
                      std::unique_ptr<can::RecordingPort>& recording);

  const board::Board& board_;
  const can::Clock& clock_;
  SetTime set_time_;
  BusSimOptions options_;
  std::unique_ptr<can::CandumpRecorder> recorder_;  // outlives the ports that feed it
  std::vector<std::string> recorded_buses_;
  std::unique_ptr<Plant> plant_;
  std::vector<DriveSlot> drives_;
  std::unique_ptr<can::Port> ft_port_;
  std::unique_ptr<can::RecordingPort> ft_recording_;
  std::unique_ptr<emulators::AtiFtEmulator> ft_;
  std::int64_t plant_step_ns_ = 0;
  std::int64_t next_plant_step_ns_ = 0;
  std::int64_t brakes_engaged_at_ns_ = -1;
};

}  // namespace ius::sim
