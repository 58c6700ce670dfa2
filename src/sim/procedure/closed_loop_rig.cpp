#include "sim/procedure/closed_loop_rig.hpp"

#include <cmath>
#include <stdexcept>

#include "control/model/model_builder.hpp"
#include "control/surface/board_build_params.hpp"
#include "geometry/brain_dome.hpp"
#include "geometry/mesh_generators.hpp"
#include "sim/plant/winkler_contact.hpp"

namespace ius::procedure {

const char* toString(Phantom phantom) {
  switch (phantom) {
    case Phantom::kPlane:
      return "plane";
    case Phantom::kSphere:
      return "sphere";
    case Phantom::kDome:
      return "dome";
  }
  return "?";
}

namespace {

board::JointArray homePosture() {
  board::JointArray q;
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

board::Board rigBoard(const RigOptions& options) {
  const std::string& board_dir = options.board_dir;
  // Empty: the sim board of the source tree this was built from (tests, demo from a checkout).
  board::Board board =
      board::loadBoard(board_dir.empty() ? std::string(IUS_SOURCE_BOARDS_DIR) + "/sim" : board_dir);
  // A coarser face grid than the board's (same stiffness per area): fast enough for ASan runs.
  board.plant->tissue.samples_length = 10;
  board.plant->tissue.samples_width = 3;
  if (options.adjust_board) options.adjust_board(board);
  return board;
}

// The phantom in its own frame, and the point where the scan starts: its top, or on the dome
// the point near the top whose normal is closest to vertical (the probe starts aligned with it,
// as after the approach of a real procedure).
geometry::TriangleMesh phantomMesh(Phantom phantom, int dome_rings, Eigen::Vector3d& start) {
  switch (phantom) {
    case Phantom::kPlane: {
      geometry::PlaneParams params;
      params.size_x = params.size_y = 0.16;
      params.divisions_x = params.divisions_y = 32;
      start = Eigen::Vector3d::Zero();
      return geometry::makePlane(params);
    }
    case Phantom::kSphere: {
      geometry::SphereCapParams params;
      params.radius = 0.08;
      params.cap_angle = 0.9;
      params.rings = 24;
      start = Eigen::Vector3d(0.0, 0.0, params.radius);
      return geometry::makeSphereCap(params);
    }
    case Phantom::kDome: {
      geometry::BrainDomeParams params;
      params.rings = dome_rings;
      const geometry::BrainDome dome(params);
      start = dome.levelCrown();
      return dome.mesh();
    }
  }
  throw std::logic_error("unknown phantom");
}

}  // namespace

ClosedLoopRig::ClosedLoopRig(const RigOptions& options)
    : board_(rigBoard(options)),
      robot_(model::buildModel(board_)),
      controller_model_(controller::makeControllerModel(board_, robot_)),
      safety_model_(safety::makeSafetyModel(board_, robot_)),
      setpoints_(controller::setpointLimitsFromBoard(board_)),
      tool_gravity_(ft::ToolGravity(board_)) {
  controller::initControllerData(controller_model_, controller_data_);
  safety::initSafetyData(safety_model_, safety_data_);
  ft_frame_ = model::frameIndex(robot_, "ft_sensor");
  if (ft_frame_ < 0) throw std::runtime_error("rig: the model has no ft_sensor frame");

  sim::PlantOptions plant_options;
  plant_options.seed = options.seed;
  plant_options.joint_friction = options.joint_friction;
  plant_options.sensor_noise = options.sensor_noise;
  plant_ = std::make_unique<sim::Plant>(board_, plant_options);
  plant_->reset(homePosture());
  const Eigen::Isometry3d tcp = plant_->state().probe_tcp;

  // Place the phantom so that its start point is start_height below the probe face.
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  geometry::TriangleMesh mesh = phantomMesh(options.phantom, options.dome_rings, start);
  const Eigen::Vector3d offset =
      tcp.translation() - Eigen::Vector3d(0, 0, options.start_height_m) - start;
  for (auto& v : mesh.vertices) v += offset;
  // The tissue touches the exact mesh; only the controller's orientation field is smoothed.
  surface::SurfaceBuildParams build = surface::buildParamsFromBoard(board_, offset + start);
  const double smoothing = build.orientation_smoothing_m;
  build.orientation_smoothing_m = 0.0;
  const surface::SurfaceBuildResult truth = surface::buildSurfaceModel(mesh, build);
  if (!truth.ok()) throw std::runtime_error("rig: surface build failed: " + truth.error);
  build.orientation_smoothing_m = smoothing;
  const surface::SurfaceBuildResult built = surface::buildSurfaceModel(std::move(mesh), build);
  if (!built.ok()) throw std::runtime_error("rig: surface build failed: " + built.error);
  surface_ = built.model;
  truth_surface_ = truth.model;
  tissue_ = std::make_unique<sim::MeshTissue>(truth_surface_);
  plant_->setTissue(tissue_.get());

  // Start the setpoints where the probe is.
  controller::updateKinematics(controller_model_, controller_data_, plant_->state().q);
  surface::closestPoint(*surface_, scratch_, controller_data_.tcp_pose.translation, point_);
  const Eigen::Vector3d x_axis = controller_data_.tcp_pose.rotation.col(0);
  const double psi = std::atan2(-x_axis.dot(point_.frame.col(1)), x_axis.dot(point_.frame.col(0)));
  start_ << point_.s.x(), point_.s.y(), point_.signed_distance, psi;
  setpoints_.reset(start_);

  loop_ = std::make_unique<sim::LockstepLoop>(
      *plant_, board_.control.rate_hz,
      [this](const sim::LoopSample& sample, sim::LoopCommand& command) {
        controlCycle(sample, command);
      });
}

void ClosedLoopRig::controlCycle(const sim::LoopSample& sample, sim::LoopCommand& command) {
  controller::updateKinematics(controller_model_, controller_data_, sample.q);
  surface::closestPoint(*surface_, scratch_, controller_data_.tcp_pose.translation, point_);
  controller::Setpoint setpoint;
  setpoints_.step(controller_model_.period_s, setpoint);

  controller::ControllerInput input;
  input.mode = controller::ControlMode::kSurfaceImpedance;
  input.q = sample.q;
  input.qdot = sample.qdot;
  input.surface_point = &point_;
  input.surface.position = setpoint.position.head<3>();
  input.surface.velocity = setpoint.velocity.head<3>();
  input.surface.psi = setpoint.position[3];
  controller::ControllerOutput output;
  controller::controllerStep(controller_model_, controller_data_, input, output);

  // The F/T force into the base frame with the measured kinematics, as the RT loop does.
  const model::Transform sensor = model::framePose(robot_, controller_data_.robot, ft_frame_);
  safety::SafetyInput safety_input;
  safety_input.cycle = sample.cycle;
  safety_input.time_s = sample.time_s;
  safety_input.q = sample.q;
  safety_input.qdot = sample.qdot;
  safety_input.tau_command = output.tau;
  safety_input.ft_valid = true;
  // As ius-control does: tare on the first sample (at rest, out of contact), then remove the
  // probe weight's change with the orientation.
  if (!tared_) {
    tare_ = sample.wrench;
    tared_ = true;
  }
  const ft::Wrench contact = tool_gravity_.apply(sample.wrench - tare_, sensor.rotation);
  safety_input.force = sensor.rotation * contact.head<3>();
  safety_input.surface_point = &point_;
  safety_input.surface_mode = true;
  safety_input.stamps = {sample.time_s, sample.time_s, sample.time_s, sample.time_s, sample.time_s};
  safety_input.kinematics = &controller_data_.robot;
  safety::SafetyOutput safety_output;
  safety::safetyStep(safety_model_, safety_data_, safety_input, safety_output);
  controller::noteAppliedTorque(controller_data_, safety_output.tau);

  command.tau = safety_output.tau;
  command.brake = !safety_output.torque_enabled;
  command.rho = controller_data_.coordinates.rho;
  command.rho_desired.head<4>() = setpoint.position;
  command.misalignment_rad = controller_data_.coordinates.axis_misalignment_rad;
  command.monitored_force = safety_output.normal_force;
  command.status = static_cast<int>(safety_output.state);
}

surface::SurfacePoint ClosedLoopRig::truthPoint(const Eigen::Vector3d& tcp) {
  surface::SurfacePoint point;
  surface::closestPoint(*surface_, truth_scratch_, tcp, point);
  return point;
}

double ClosedLoopRig::tissueForceAt(const Eigen::Isometry3d& tcp, double d) {
  const surface::SurfacePoint point = truthPoint(tcp.translation());
  const Eigen::Matrix3d rotation = tcp.linear();
  const sim::WinklerContact contact(board_.plant->tissue);
  sim::MeshTissue tissue(truth_surface_);
  const sim::ContactWrench wrench =
      contact.compute(tissue, rotation, point.point + d * point.normal, Eigen::Vector3d::Zero(),
                      Eigen::Vector3d::Zero());
  return wrench.force.dot(point.normal);
}

}  // namespace ius::procedure
