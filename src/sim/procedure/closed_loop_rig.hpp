#pragma once
// The closed loop of issue 3 item 8, assembled from the real parts: the MuJoCo plant with the
// Winkler tissue on a phantom mesh, closed in lockstep by the control core that ius-control
// runs (core::ControlCore::step: commands, surface query, setpoints, impedance law, F/T tare and
// tool-gravity compensation, safety monitor). The core reads the plant through PlantRobotIo, on
// the input ius-control builds, and the rig applies the core's requests (tare, enable, torque
// off) the way ius-control's loop does: read -> step -> tare / enable / disable -> send.
//
// The operator's side: commands go through ControlCore::apply (command()), as from the command
// socket, with its checks. The core starts latched `restarted`; the constructor brings it up
// as an operator would (bringUp(): reset, the drives enabled, the F/T tared verified out of
// contact) unless RigOptions::bring_up is false. The probe must therefore start more than
// core::ControlCore::kTareClearance above the surface, at rest.
//
// Each cycle's trace row (sim::TraceRow) carries the core's torque, rho and rho_d, the
// monitored normal force and the safety state (status).
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "board/board.hpp"
#include "control/core/control_core.hpp"
#include "control/runtime/command.hpp"
#include "control/runtime/command_result.hpp"
#include "control/surface/closest_point.hpp"
#include "control/surface/surface_model.hpp"
#include "control/surface/surface_slot.hpp"
#include "geometry/triangle_mesh.hpp"
#include "sim/lockstep/lockstep_loop.hpp"
#include "sim/plant/mesh_tissue.hpp"
#include "sim/plant/plant.hpp"
#include "sim/procedure/plant_robot_io.hpp"

namespace ius::procedure {

// kMesh: a phantom brought as a mesh (RigOptions::phantom_mesh, e.g. the real cortex cap).
enum class Phantom { kPlane, kSphere, kDome, kMesh };
const char* toString(Phantom phantom);

struct RigOptions {
  Phantom phantom = Phantom::kPlane;
  // Probe face above the surface at the start: more than the core's tare clearance (3 mm).
  double start_height_m = 0.005;
  std::uint64_t seed = 1;
  bool joint_friction = true;
  bool sensor_noise = true;
  // BrainDomeParams::rings (6 rings^2 triangles): 80 gives ~38k triangles, 1.3 mm edges, near
  // the density perception delivers; at 40 the 2.6 mm facets' edges show in the torque.
  int dome_rings = 80;
  std::string board_dir;                            // empty: the source tree's boards/sim
  std::function<void(board::Board&)> adjust_board;  // e.g. a test isolating one safety watch
  bool bring_up = true;  // false: the core stays latched `restarted` until bringUp()
  // Phantom::kMesh only: the tissue's mesh in its own frame (metres, outward normals) and the
  // point of it the probe starts above (default: its highest vertex along +z). The controller
  // gets the same mesh through the board's surface preparation (weld, region cut, smoothing),
  // or `controller_mesh` if given (e.g. a coarser scan of the same tissue), in the same frame.
  std::shared_ptr<const geometry::TriangleMesh> phantom_mesh;
  std::optional<Eigen::Vector3d> phantom_start;
  std::shared_ptr<const geometry::TriangleMesh> controller_mesh;
};

// The board a rig runs on: options.board_dir (empty: the source tree's sim board) with a coarse
// face grid for the plant and options.adjust_board applied.
board::Board rigBoard(const RigOptions& options);

class ClosedLoopRig {
 public:
  // Throws std::runtime_error when the surface cannot be built or the bring-up fails.
  explicit ClosedLoopRig(const RigOptions& options);
  ~ClosedLoopRig();
  ClosedLoopRig(const ClosedLoopRig&) = delete;
  ClosedLoopRig& operator=(const ClosedLoopRig&) = delete;

  // The operator's reset, then cycles until the F/T tare is verified (at most 1 s): afterwards
  // the core holds the arm, torque on, and takes surface commands. Clears the trace. Throws
  // std::runtime_error naming what failed (the reset's refusal, no verified tare).
  void bringUp();
  // An operator command through ControlCore::apply (its sequence is numbered here). A deferred
  // one (reset) runs cycles until it is answered (at most 2 s).
  runtime::CommandResult command(runtime::Command command);
  // `contact d_d` and `raster s1 s2 length width spacing speed` (docs/command-protocol.md).
  runtime::CommandResult contact(double distance_m);
  runtime::CommandResult raster(const runtime::RasterPattern& pattern);
  // The operator's stop (category 1), latched at the next cycle.
  void requestStop() { core_->requestStop(); }

  sim::Plant& plant() { return *plant_; }
  sim::LockstepLoop& loop() { return *loop_; }
  core::ControlCore& core() { return *core_; }
  const PlantRobotIo& io() const { return io_; }
  const core::CoreOutput& output() const { return output_; }
  const controller::SetpointGenerator& setpoints() const { return core_->setpoints(); }
  const board::Board& board() const { return board_; }
  const controller::ControllerModel& controllerModel() const { return core_->controllerModel(); }
  const safety::SafetyData& safetyData() const { return core_->safetyData(); }
  const surface::SurfaceModel& surface() const { return *surface_; }
  // The probe's own (s1, s2, d, psi) after the bring-up: where a surface command starts rho_d.
  const Eigen::Vector4d& start() const { return start_; }
  // Cycles the bring-up took (reset to verified tare).
  std::int64_t bringUpCycles() const { return bring_up_cycles_; }

  // Truth: the probe TCP's signed distance and the surface normal at its closest point (the
  // normal at the probe-footprint scale: the orientation the procedure asks for).
  surface::SurfacePoint truthPoint(const Eigen::Vector3d& tcp);
  // The static tissue force (along the normal) for the probe with the orientation of `tcp`, its
  // centre at distance d along the normal from the surface point under `tcp`: the tissue half
  // of the series spring.
  double tissueForceAt(const Eigen::Isometry3d& tcp, double d);
  // The tissue's own surface (the exact phantom mesh, no smoothing), and its point under `tcp`.
  const surface::SurfaceModel& truthSurface() const { return *truth_surface_; }
  surface::SurfacePoint tissuePoint(const Eigen::Vector3d& tcp);
  // The tissue's unit normal averaged over the probe face of `tcp`: the face (the board's
  // Winkler face size) is sampled on a grid; each sample's closest tissue point contributes
  // its face normal. The orientation a flat face can have on a folded surface.
  Eigen::Vector3d faceAveragedTissueNormal(const Eigen::Isometry3d& tcp);

 private:
  void controlCycle(const sim::LoopSample& sample, sim::LoopCommand& command);
  void updateStart();

  board::Board board_;
  std::shared_ptr<const surface::SurfaceModel> surface_;        // the controller's
  std::shared_ptr<const surface::SurfaceModel> truth_surface_;  // the tissue's exact mesh
  surface::SurfaceSlot slot_;                                   // hands surface_ to the core
  surface::QueryScratch scratch_;
  surface::QueryScratch truth_scratch_;
  surface::QueryScratch tissue_scratch_;
  std::unique_ptr<sim::MeshTissue> tissue_;
  std::unique_ptr<sim::Plant> plant_;
  std::unique_ptr<core::ControlCore> core_;
  PlantRobotIo io_;
  ipc::RobotStateSample state_;
  core::CoreOutput output_;
  std::unique_ptr<sim::LockstepLoop> loop_;
  std::uint64_t sequence_ = 0;
  bool deferred_ready_ = false;
  runtime::CommandResult deferred_;
  std::int64_t bring_up_cycles_ = 0;
  Eigen::Vector4d start_ = Eigen::Vector4d::Zero();
};

}  // namespace ius::procedure
