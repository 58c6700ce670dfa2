#include "bus_rig.hpp"

#include <unistd.h>

#include <stdexcept>

#include "control/model/model_builder.hpp"
#include "control/surface/board_build_params.hpp"
#include "drivers/can/virtual_bus.hpp"

namespace ius::integration {

namespace {
int g_rig_counter = 0;
}

BusRig::BusRig(const board::Board& board, const BusRigOptions& options)
    : board_(board),
      prefix_("it" + std::to_string(getpid()) + "_" + std::to_string(g_rig_counter++) + "_") {
  period_ns_ = static_cast<std::int64_t>(1e9 / board_.control.rate_hz + 0.5);
  scene_ = sim::makeDomeScene(sim::defaultBaseTPhantom(), 40);
  // The tissue touches the exact mesh (the simulator's); the controller gets the board's
  // scanning surface of the same mesh (smoothed orientation field).
  surface::SurfaceBuildParams build = surface::buildParamsFromBoard(board_, scene_.crown);
  build.orientation_smoothing_m = 0.0;
  const surface::SurfaceBuildResult truth = surface::buildSurfaceModel(scene_.mesh, build);
  if (!truth.ok()) throw std::runtime_error("rig: surface build failed: " + truth.error);
  truth_surface_ = truth.model;
  tissue_ = std::make_unique<sim::MeshTissue>(truth_surface_);
  const surface::SurfaceBuildResult built =
      surface::buildSurfaceModel(scene_.mesh, surface::buildParamsFromBoard(board_, scene_.crown));
  if (!built.ok()) throw std::runtime_error("rig: surface build failed: " + built.error);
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

  options_ = options;
  // The mesh perception would publish: the same phantom, handed over through the slot.
  slot_.publish(surface_);
  restartControl();
}

void BusRig::restartControl() {
  core_.reset();
  io_.reset();
  apps::CanRobotIoOptions io_options;
  io_options.clock = &clock_;
  io_options.bus_prefix = prefix_;
  io_options.fault_spec = options_.control_faults;
  io_ = std::make_unique<apps::CanRobotIo>(board_, io_options);
  core_ = std::make_unique<core::ControlCore>(board_, &slot_);
  output_ = core::CoreOutput{};
  deferred_ready_ = false;
}

runtime::CommandResult BusRig::command(runtime::Command command) {
  command.sequence = ++sequence_;
  const core::ApplyOutcome outcome = core_->apply(command);
  if (!outcome.pending) return outcome.result;
  for (int c = 0; c < 2000 && !deferred_ready_; ++c) cycle();
  deferred_ready_ = false;
  return deferred_;
}

BusRig::~BusRig() {
  core_.reset();
  io_.reset();
  sim_.reset();
  for (const board::Bus& bus : board_.buses) {
    can::VirtualBusPort::unlink(sim::virtualBusName(bus, prefix_));
  }
}

bool BusRig::startup(int max_ms, bool reset) {
  for (int ms = 0; ms < max_ms; ++ms) {
    const canopen::StartupStatus s = io_->startup();
    if (s == canopen::StartupStatus::kFailed) {
      throw std::runtime_error("rig: start-up failed: " + io_->startupError());
    }
    if (s == canopen::StartupStatus::kReady) {
      for (int c = 0; c < 20; ++c) cycle();  // feedback flowing, the core still latched
      if (!reset) return true;
      runtime::Command reset_command;
      reset_command.type = runtime::CommandType::kReset;
      if (command(reset_command).refusal != runtime::Refusal::kNone) return false;
      // The drives go to Operation Enabled through the cycle.
      for (int c = 0; c < 200; ++c) {
        cycle();
        if (sim_->allEnabled() && output_.torque_enabled &&
            core_->safetyData().state == safety::SafetyState::kNormal && cycle_ > 20) {
          return true;
        }
      }
      return false;
    }
    sim_->advance(period_ns_);
  }
  return false;
}

void BusRig::controlSide() {
  const bool ok = io_->read(state_);
  // The same input as ControlLoop builds (the I/O's clock is the rig's shared clock).
  core::CoreInput in = core::coreInputFromIo(*io_, state_, ok, cycle_);
  if (client_alive_) command_stamp_s_ = in.time_s;
  in.command_stamp_s = command_stamp_s_;
  core_->step(in, output_);
  core::applyRequestsToIo(output_, *io_);
  if (core_->takeDeferredResult(deferred_)) deferred_ready_ = true;
  io_->sendTorque(output_.tau);
}

void BusRig::cycle() {
  controlSide();
  sim_->advance(period_ns_);
  ++cycle_;
}

void BusRig::runFor(double seconds) {
  const auto n = static_cast<std::int64_t>(seconds * board_.control.rate_hz + 0.5);
  for (std::int64_t i = 0; i < n; ++i) cycle();
}

double BusRig::holdError() const {
  const sim::PlantState& s = sim_->plant().state();
  return (s.q_true - core_->jointTarget()).cwiseAbs().maxCoeff();
}

}  // namespace ius::integration
