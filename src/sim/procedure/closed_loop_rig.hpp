#pragma once
// The closed loop of issue 3 item 8, assembled from the real parts: the MuJoCo plant with the
// Winkler tissue on a phantom mesh, and in the controller callback the surface query, the
// setpoint generator, the impedance controller and the safety monitor, exactly in RT order.
#include <functional>
#include <memory>
#include <string>

#include "board/board.hpp"
#include "control/controller/controller.hpp"
#include "control/controller/setpoint_generator.hpp"
#include "control/safety/safety_monitor.hpp"
#include "control/surface/closest_point.hpp"
#include "control/surface/surface_model.hpp"
#include "drivers/ft/tool_gravity.hpp"
#include "sim/lockstep/lockstep_loop.hpp"
#include "sim/plant/mesh_tissue.hpp"
#include "sim/plant/plant.hpp"

namespace ius::procedure {

enum class Phantom { kPlane, kSphere, kDome };
const char* toString(Phantom phantom);

struct RigOptions {
  Phantom phantom = Phantom::kPlane;
  double start_height_m = 0.005;  // probe face above the surface at the start
  std::uint64_t seed = 1;
  bool joint_friction = true;
  bool sensor_noise = true;
  // BrainDomeParams::rings (6 rings^2 triangles): 80 gives ~38k triangles, 1.3 mm edges, near
  // the density perception delivers; at 40 the 2.6 mm facets' edges show in the torque.
  int dome_rings = 80;
  std::string board_dir;                            // empty: the source tree's boards/sim
  std::function<void(board::Board&)> adjust_board;  // e.g. a test isolating one safety watch
};

class ClosedLoopRig {
 public:
  explicit ClosedLoopRig(const RigOptions& options);

  sim::Plant& plant() { return *plant_; }
  sim::LockstepLoop& loop() { return *loop_; }
  controller::SetpointGenerator& setpoints() { return setpoints_; }
  const board::Board& board() const { return board_; }
  const controller::ControllerModel& controllerModel() const { return controller_model_; }
  const safety::SafetyData& safetyData() const { return safety_data_; }
  const surface::SurfaceModel& surface() const { return *surface_; }
  // rho_d at the start: the probe's own (s1, s2, d, psi), so nothing jumps.
  const Eigen::Vector4d& start() const { return start_; }

  // Truth: the probe TCP's signed distance and the surface normal at its closest point (the
  // normal at the probe-footprint scale: the orientation the procedure asks for).
  surface::SurfacePoint truthPoint(const Eigen::Vector3d& tcp);
  // The static tissue force (along the normal) for the probe with the orientation of `tcp`, its
  // centre at distance d along the normal from the surface point under `tcp`: the tissue half
  // of the series spring.
  double tissueForceAt(const Eigen::Isometry3d& tcp, double d);

 private:
  void controlCycle(const sim::LoopSample& sample, sim::LoopCommand& command);

  board::Board board_;
  model::Model robot_;
  controller::ControllerModel controller_model_;
  controller::ControllerData controller_data_;
  safety::SafetyModel safety_model_;
  safety::SafetyData safety_data_;
  std::shared_ptr<const surface::SurfaceModel> surface_;        // the controller's
  std::shared_ptr<const surface::SurfaceModel> truth_surface_;  // the tissue's exact mesh
  surface::QueryScratch scratch_;
  surface::QueryScratch truth_scratch_;
  surface::SurfacePoint point_;
  std::unique_ptr<sim::MeshTissue> tissue_;
  std::unique_ptr<sim::Plant> plant_;
  std::unique_ptr<sim::LockstepLoop> loop_;
  controller::SetpointGenerator setpoints_;
  model::FrameIndex ft_frame_ = -1;
  ft::ToolGravityCompensation tool_gravity_;
  ft::Wrench tare_ = ft::Wrench::Zero();
  bool tared_ = false;
  Eigen::Vector4d start_ = Eigen::Vector4d::Zero();
};

}  // namespace ius::procedure
