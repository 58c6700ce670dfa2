#include "sim/procedure/closed_loop_rig.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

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
    case Phantom::kMesh:
      return "mesh";
  }
  return "?";
}

namespace {

board::JointArray homePosture() {
  board::JointArray q;
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

// The phantom in its own frame, and the point where the scan starts: its top, or on the dome
// the point near the top whose normal is closest to vertical (the probe starts aligned with it,
// as after the approach of a real procedure).
geometry::TriangleMesh phantomMesh(const RigOptions& options, Eigen::Vector3d& start) {
  switch (options.phantom) {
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
      params.rings = options.dome_rings;
      const geometry::BrainDome dome(params);
      start = dome.levelCrown();
      return dome.mesh();
    }
    case Phantom::kMesh: {
      if (!options.phantom_mesh || options.phantom_mesh->vertices.empty()) {
        throw std::invalid_argument("rig: phantom = mesh needs RigOptions::phantom_mesh");
      }
      if (options.phantom_start) {
        start = *options.phantom_start;
      } else {
        start = options.phantom_mesh->vertices.front();
        for (const Eigen::Vector3d& v : options.phantom_mesh->vertices) {
          if (v.z() > start.z()) start = v;
        }
      }
      return *options.phantom_mesh;
    }
  }
  throw std::logic_error("unknown phantom");
}

}  // namespace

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

ClosedLoopRig::ClosedLoopRig(const RigOptions& options) : board_(rigBoard(options)), io_(board_) {
  if (options.bring_up && !(options.start_height_m > core::ControlCore::kTareClearance)) {
    throw std::invalid_argument("rig: start_height_m = " + std::to_string(options.start_height_m) +
                                ": the F/T is tared only with the probe more than " +
                                std::to_string(core::ControlCore::kTareClearance) +
                                " m clear of the surface");
  }
  sim::PlantOptions plant_options;
  plant_options.seed = options.seed;
  plant_options.joint_friction = options.joint_friction;
  plant_options.sensor_noise = options.sensor_noise;
  plant_ = std::make_unique<sim::Plant>(board_, plant_options);
  plant_->reset(homePosture());
  const Eigen::Isometry3d tcp = plant_->state().probe_tcp;

  // Place the phantom so that its start point is start_height below the probe face.
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  geometry::TriangleMesh mesh = phantomMesh(options, start);
  const Eigen::Vector3d offset =
      tcp.translation() - Eigen::Vector3d(0, 0, options.start_height_m) - start;
  for (auto& v : mesh.vertices) v += offset;
  geometry::TriangleMesh controller_mesh = mesh;
  if (options.phantom == Phantom::kMesh && options.controller_mesh) {
    controller_mesh = *options.controller_mesh;
    for (auto& v : controller_mesh.vertices) v += offset;
  }
  // The tissue touches the exact mesh (no smoothing of any kind); the controller's surface is
  // prepared as ius-control prepares a published mesh (the board's scan section).
  surface::SurfaceBuildParams build = surface::buildParamsFromBoard(board_, offset + start);
  // A face-averaged field is built for the yaw the probe holds: here the home posture's, with
  // the array along its probe x (the board's length_direction is the procedure's).
  build.orientation_face.length_direction = tcp.linear().col(0);
  surface::SurfaceBuildParams exact = build;
  exact.orientation_smoothing_m = 0.0;
  exact.orientation_face = {};
  exact.smooth_max_edge_m = 0.0;
  exact.envelope.reset();
  const surface::SurfaceBuildResult truth = surface::buildSurfaceModel(std::move(mesh), exact);
  if (!truth.ok()) throw std::runtime_error("rig: surface build failed: " + truth.error);
  const surface::SurfaceBuildResult built =
      surface::buildSurfaceModel(std::move(controller_mesh), build);
  if (!built.ok()) throw std::runtime_error("rig: surface build failed: " + built.error);
  surface_ = built.model;
  truth_surface_ = truth.model;
  tissue_ = std::make_unique<sim::MeshTissue>(truth_surface_);
  plant_->setTissue(tissue_.get());

  // The mesh perception would publish, handed to the core as ius-control's ingest does.
  slot_.publish(surface_);
  core_ = std::make_unique<core::ControlCore>(board_, &slot_);
  loop_ = std::make_unique<sim::LockstepLoop>(
      *plant_, board_.control.rate_hz,
      [this](const sim::LoopSample& sample, sim::LoopCommand& command) {
        controlCycle(sample, command);
      });
  loop_->run(1);  // the first feedback: the core knows q (a reset needs it)
  updateStart();
  if (options.bring_up) bringUp();
}

ClosedLoopRig::~ClosedLoopRig() {
  loop_.reset();
  core_.reset();  // the slot's reader first
}

void ClosedLoopRig::bringUp() {
  const std::int64_t first = loop_->cycle();
  runtime::Command reset;
  reset.type = runtime::CommandType::kReset;
  const runtime::CommandResult result = command(reset);
  if (result.refusal != runtime::Refusal::kNone) {
    throw std::runtime_error("rig: bring-up: " + runtime::describeCommandResult(result));
  }
  const std::int64_t max_cycles = std::llround(1.0 / loop_->period());
  for (std::int64_t c = 0; c < max_cycles && core_->tare() != core::TareState::kVerified; ++c) {
    loop_->run(1);
  }
  if (core_->tare() != core::TareState::kVerified) {
    throw std::runtime_error(std::string("rig: bring-up: no verified F/T tare within 1 s (tare ") +
                             core::toString(core_->tare()) + ", safety " +
                             safety::toString(core_->safetyData().state) + ")");
  }
  bring_up_cycles_ = loop_->cycle() - first;
  updateStart();
  loop_->clearTrace();
}

runtime::CommandResult ClosedLoopRig::command(runtime::Command command) {
  command.sequence = ++sequence_;
  const core::ApplyOutcome outcome = core_->apply(command);
  if (!outcome.pending) return outcome.result;
  const std::int64_t max_cycles = std::llround(2.0 / loop_->period());
  deferred_ready_ = false;
  for (std::int64_t c = 0; c < max_cycles && !deferred_ready_; ++c) loop_->run(1);
  if (!deferred_ready_) {
    runtime::CommandResult unanswered = outcome.result;
    unanswered.refusal = runtime::Refusal::kNotAcknowledged;
    return unanswered;
  }
  deferred_ready_ = false;
  return deferred_;
}

runtime::CommandResult ClosedLoopRig::contact(double distance_m) {
  runtime::Command contact;
  contact.type = runtime::CommandType::kContact;
  contact.distance_m = distance_m;
  return command(contact);
}

runtime::CommandResult ClosedLoopRig::raster(const runtime::RasterPattern& pattern) {
  runtime::Command raster;
  raster.type = runtime::CommandType::kRaster;
  raster.raster = pattern;
  return command(raster);
}

// The probe's (s1, s2, d, psi) as the core's startSurfaceMode() takes it.
void ClosedLoopRig::updateStart() {
  const controller::ControllerData& data = core_->controllerData();
  surface::SurfacePoint point;
  surface::closestPoint(*surface_, scratch_, data.tcp_pose.translation, point);
  const Eigen::Vector3d x_axis = data.tcp_pose.rotation.col(0);
  const double psi = std::atan2(-x_axis.dot(point.frame.col(1)), x_axis.dot(point.frame.col(0)));
  start_ << point.s.x(), point.s.y(), point.signed_distance, psi;
}

// One cycle of ius-control's loop (ControlLoop::run) on the plant's I/O.
void ClosedLoopRig::controlCycle(const sim::LoopSample& sample, sim::LoopCommand& command) {
  io_.latch(sample);
  const bool joints_ok = io_.read(state_);
  core::CoreInput input = core::coreInputFromIo(io_, state_, joints_ok, sample.cycle);
  input.command_stamp_s = input.time_s;  // the supervising client (the rig) is always alive
  core_->step(input, output_);
  core::applyRequestsToIo(output_, io_);
  if (core_->takeDeferredResult(deferred_)) deferred_ready_ = true;
  io_.sendTorque(output_.tau);

  command.tau = io_.torque();
  command.brake = io_.brakesEngaged();
  const controller::ControllerData& data = core_->controllerData();
  command.rho = data.coordinates.rho;
  command.rho_desired.head<4>() = core_->setpoint().position;
  command.misalignment_rad = data.coordinates.axis_misalignment_rad;
  command.monitored_force = output_.normal_force_n;
  command.status = static_cast<int>(output_.safety);
}

surface::SurfacePoint ClosedLoopRig::truthPoint(const Eigen::Vector3d& tcp) {
  surface::SurfacePoint point;
  surface::closestPoint(*surface_, truth_scratch_, tcp, point);
  return point;
}

surface::SurfacePoint ClosedLoopRig::tissuePoint(const Eigen::Vector3d& tcp) {
  surface::SurfacePoint point;
  surface::closestPoint(*truth_surface_, tissue_scratch_, tcp, point);
  return point;
}

Eigen::Vector3d ClosedLoopRig::faceAveragedTissueNormal(const Eigen::Isometry3d& tcp) {
  const board::TissueContact& face = board_.plant->tissue;
  // 1 mm apart, as ius run's truth (orchestrator/run/scan_truth.cpp): 9 x 3 points alias the
  // folds (the dome's raster 1.84 deg on 9 x 3, 1.65 converged).
  constexpr int kAlong = 41, kAcross = 13;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < kAlong; ++i) {
    for (int j = 0; j < kAcross; ++j) {
      const Eigen::Vector3d local((i + 0.5) / kAlong - 0.5, (j + 0.5) / kAcross - 0.5, 0.0);
      const Eigen::Vector3d sample =
          tcp * Eigen::Vector3d(local.x() * face.face_length_m, local.y() * face.face_width_m, 0);
      surface::SurfacePoint point;
      surface::closestPoint(*truth_surface_, tissue_scratch_, sample, point);
      sum += truth_surface_->face_normals[static_cast<std::size_t>(point.triangle)];
    }
  }
  return sum.normalized();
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
