#pragma once
// The whole simulated system in one process, on one simulated clock, for the safety-limit
// harness's lockstep mode: ius-sim's BusSimulator (plant, CiA 402 drive and ATI F/T emulators)
// and ius-control's CanRobotIo + ControlCore over the board's virtual buses, with a fault hook at
// every boundary reachable here: the control-side ports' fault injector (fault_spec), the
// emulators (silent, fault, encoder and F/T faults), the control side's clock (a jump), the
// cycle's overrun flag, the supervisor's heartbeat, and the mesh path (a real MeshWriter, the
// MeshIngest and SurfaceSwap that ius-control runs, onto the same SurfaceSlot).
// Each control period: control side (read, step, send, as ControlLoop::run), then the simulator
// runs the buses and the plant for one period. Deterministic for a board and fault spec.
// Built on the pattern of tests/integration/bus_rig (a test helper), as a library class.
#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "apps/control/can_robot_io.hpp"
#include "apps/control/mesh_ingest.hpp"
#include "apps/control/surface_swap.hpp"
#include "board/board.hpp"
#include "control/core/control_core.hpp"
#include "control/runtime/command_result.hpp"
#include "control/surface/surface_slot.hpp"
#include "drivers/can/clock.hpp"
#include "ipc/mesh_channel.hpp"
#include "sim/bus_sim/bus_simulator.hpp"
#include "sim/bus_sim/phantom_scene.hpp"
#include "sim/plant/mesh_tissue.hpp"

namespace ius::harness {

// The simulated clock as the control side reads it: the simulator's, plus a jump the harness
// can add (a clock that leaps forward).
class JumpableClock final : public can::Clock {
 public:
  explicit JumpableClock(const can::Clock& base) : base_(base) {}
  std::int64_t nowNs() const override {
    return base_.nowNs() + offset_.load(std::memory_order_acquire);
  }
  void jump(std::int64_t delta_ns) { offset_.fetch_add(delta_ns, std::memory_order_acq_rel); }

 private:
  const can::Clock& base_;
  std::atomic<std::int64_t> offset_{0};
};

struct HarnessRigOptions {
  std::string control_faults;  // fault spec on every ius-control port (times from the start)
  double start_height_m = 0.005;
  std::string mesh_shm;  // non-empty: the mesh path (writer, ingest, surface swap) on this name
};

class HarnessRig {
 public:
  HarnessRig(const board::Board& board, const HarnessRigOptions& options);
  ~HarnessRig();
  HarnessRig(const HarnessRig&) = delete;
  HarnessRig& operator=(const HarnessRig&) = delete;

  // Brings the CANopen masters up (NMT, SDO mapping) and runs 20 cycles with feedback flowing;
  // the core stays latched `restarted`. Throws std::runtime_error if start-up fails.
  void startup(int max_ms = 5000);
  // An operator command as ControlLoop applies it; pending ones (reset) answer through
  // takeDeferred() on a later cycle.
  core::ApplyOutcome apply(runtime::Command command);
  // The operator's stop channel (requestStop), latched at the next step.
  void requestStop() { core_->requestStop(); }
  bool takeDeferred(runtime::CommandResult& result);
  // A restarted ius-control: new CAN I/O and core on the same buses, plant and surface slot.
  void restartControl();

  void setClientAlive(bool alive) { client_alive_ = alive; }
  void setOverrun(bool overrun) { overrun_ = overrun; }
  // The control side keeps cycling while bus time stands still (no frame moves).
  void setClockStalled(bool stalled) { stalled_ = stalled; }
  void jumpControlClock(double seconds);

  // One control period.
  void cycle();
  // One cycle's control side alone (read, step, send), without the simulator.
  void controlSide();

  const board::Board& board() const { return board_; }
  sim::BusSimulator& sim() { return *sim_; }
  apps::CanRobotIo& io() { return *io_; }
  core::ControlCore& core() { return *core_; }
  const core::CoreOutput& output() const { return output_; }
  const ipc::RobotStateSample& state() const { return state_; }
  std::int64_t cycles() const { return cycle_; }
  double timeS() const { return static_cast<double>(clock_.nowNs()) * 1e-9; }
  double ioCreatedAtS() const { return io_created_s_; }
  double holdError() const;
  surface::SurfaceSlot& slot() { return slot_; }
  const sim::PhantomScene& scene() const { return scene_; }

  // The mesh path (only with options.mesh_shm).
  bool hasMeshPath() const { return writer_ != nullptr; }
  ipc::MeshWriter& meshWriter() { return *writer_; }
  apps::MeshIngest& meshIngest() { return *ingest_; }
  // The writer unlinks and recreates its region (a restarted perception process).
  void restartMeshWriter();

 private:
  board::Board board_;
  std::string prefix_;
  can::ManualClock clock_{can::kNsPerS};
  JumpableClock control_clock_{clock_};
  sim::PhantomScene scene_;
  std::shared_ptr<const surface::SurfaceModel> surface_;
  std::shared_ptr<const surface::SurfaceModel> truth_surface_;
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
  bool overrun_ = false;
  bool stalled_ = false;
  double command_stamp_s_ = 0.0;
  double io_created_s_ = 0.0;
  bool deferred_ready_ = false;
  runtime::CommandResult deferred_;
  HarnessRigOptions options_;
  std::unique_ptr<apps::SurfaceSwap> swap_;
  std::unique_ptr<ipc::MeshWriter> writer_;
  std::unique_ptr<apps::MeshIngest> ingest_;
};

}  // namespace ius::harness
