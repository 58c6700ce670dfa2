#include "harness/harness_rig.hpp"

#include <unistd.h>

#include <stdexcept>

#include "apps/control/mesh_distance.hpp"
#include "control/model/model_builder.hpp"
#include "control/surface/board_build_params.hpp"
#include "drivers/can/virtual_bus.hpp"

namespace ius::harness {

namespace {
std::atomic<int> g_rig_counter{0};
}

HarnessRig::HarnessRig(const board::Board& board, const HarnessRigOptions& options)
    : board_(board),
      prefix_("hr" + std::to_string(getpid()) + "_" + std::to_string(g_rig_counter++) + "_"),
      options_(options) {
  period_ns_ = static_cast<std::int64_t>(1e9 / board_.control.rate_hz + 0.5);
  scene_ = sim::makeDomeScene(sim::defaultBaseTPhantom(), 40);
  // The tissue touches the exact mesh; the controller gets the board's scanning surface of the
  // same mesh (smoothed orientation field), as perception would publish it.
  surface::SurfaceBuildParams build = surface::buildParamsFromBoard(board_, scene_.crown);
  build.orientation_smoothing_m = 0.0;
  const surface::SurfaceBuildResult truth = surface::buildSurfaceModel(scene_.mesh, build);
  if (!truth.ok()) throw std::runtime_error("harness rig: surface build failed: " + truth.error);
  truth_surface_ = truth.model;
  tissue_ = std::make_unique<sim::MeshTissue>(truth_surface_);
  const surface::SurfaceBuildResult built =
      surface::buildSurfaceModel(scene_.mesh, surface::buildParamsFromBoard(board_, scene_.crown));
  if (!built.ok()) throw std::runtime_error("harness rig: surface build failed: " + built.error);
  surface_ = built.model;

  const model::Model robot = model::buildModel(board_);
  model::JointVector posture;
  for (int i = 0; i < 7; ++i) posture[i] = board_.gains.nullspace.posture[i];
  sim::BusSimOptions sim_options;
  sim_options.bus_prefix = prefix_;
  sim_options.tissue = tissue_.get();
  sim_options.start_q =
      sim::postureAboveSurface(robot, *surface_, scene_.crown, options.start_height_m, posture);
  for (const board::Bus& bus : board_.buses) {
    can::VirtualBusPort::unlink(sim::virtualBusName(bus, prefix_));
  }
  sim_ = std::make_unique<sim::BusSimulator>(
      board_, clock_, [this](std::int64_t t) { clock_.set(t); }, sim_options);
  slot_.publish(surface_);

  if (!options_.mesh_shm.empty()) {
    writer_ = std::make_unique<ipc::MeshWriter>(options_.mesh_shm);
    swap_ = std::make_unique<apps::SurfaceSwap>(board_, slot_);
    apps::MeshIngestHooks hooks;
    hooks.in_contact = [this] { return output_.in_contact; };
    hooks.distance_to = [this](const geometry::TriangleMesh& mesh) -> std::optional<double> {
      return apps::signedDistanceToMesh(mesh, core_->controllerData().tcp_pose.translation);
    };
    swap_->attachTo(hooks);
    ingest_ = std::make_unique<apps::MeshIngest>(options_.mesh_shm, hooks, 0.001);
  }
  restartControl();
}

HarnessRig::~HarnessRig() {
  ingest_.reset();
  writer_.reset();
  core_.reset();
  io_.reset();
  sim_.reset();
  for (const board::Bus& bus : board_.buses) {
    can::VirtualBusPort::unlink(sim::virtualBusName(bus, prefix_));
  }
}

void HarnessRig::restartControl() {
  core_.reset();
  io_.reset();
  apps::CanRobotIoOptions io_options;
  io_options.clock = &control_clock_;
  io_options.bus_prefix = prefix_;
  io_options.fault_spec = options_.control_faults;
  io_ = std::make_unique<apps::CanRobotIo>(board_, io_options);
  io_created_s_ = static_cast<double>(control_clock_.nowNs()) * 1e-9;
  core_ = std::make_unique<core::ControlCore>(board_, &slot_);
  output_ = core::CoreOutput{};
  deferred_ready_ = false;
}

void HarnessRig::restartMeshWriter() {
  if (!writer_) return;
  writer_.reset();  // unlinks its region
  writer_ = std::make_unique<ipc::MeshWriter>(options_.mesh_shm);
}

void HarnessRig::startup(int max_ms) {
  for (int ms = 0; ms < max_ms; ++ms) {
    const canopen::StartupStatus s = io_->startup();
    if (s == canopen::StartupStatus::kFailed) {
      throw std::runtime_error("harness rig: start-up failed: " + io_->startupError());
    }
    if (s == canopen::StartupStatus::kReady) {
      for (int c = 0; c < 20; ++c) cycle();
      return;
    }
    sim_->advance(period_ns_);
  }
  throw std::runtime_error("harness rig: the masters did not start within " +
                           std::to_string(max_ms) + " ms");
}

core::ApplyOutcome HarnessRig::apply(runtime::Command command) {
  command.sequence = ++sequence_;
  command_stamp_s_ = static_cast<double>(control_clock_.nowNs()) * 1e-9;
  return core_->apply(command);
}

bool HarnessRig::takeDeferred(runtime::CommandResult& result) {
  if (!deferred_ready_) return false;
  deferred_ready_ = false;
  result = deferred_;
  return true;
}

void HarnessRig::jumpControlClock(double seconds) {
  control_clock_.jump(static_cast<std::int64_t>(seconds * 1e9));
}

void HarnessRig::controlSide() {
  const bool ok = io_->read(state_);
  core::CoreInput in = core::coreInputFromIo(*io_, state_, ok, cycle_);
  in.overrun = overrun_;
  if (client_alive_) command_stamp_s_ = in.time_s;
  in.command_stamp_s = command_stamp_s_;
  core_->step(in, output_);
  core::applyRequestsToIo(output_, *io_);
  if (core_->takeDeferredResult(deferred_)) deferred_ready_ = true;
  io_->sendTorque(output_.tau);
}

void HarnessRig::cycle() {
  controlSide();
  if (!stalled_) sim_->advance(period_ns_);
  ++cycle_;
}

double HarnessRig::holdError() const {
  const sim::PlantState& s = sim_->plant().state();
  return (s.q_true - core_->jointTarget()).cwiseAbs().maxCoeff();
}

}  // namespace ius::harness
