#include "perception/live/gated_robot_link.hpp"

#include "orchestrator/orchestrator_error.hpp"
#include "orchestrator/sim_gate.hpp"
#include "perception/live/live_error.hpp"

namespace ius::perception {

GatedRobotLink::GatedRobotLink(std::string socket_path, const std::string& state_shm,
                               const std::string& clock_name, double control_rate_hz,
                               double wall_timeout_s, double poll_step_s)
    : socket_path_(std::move(socket_path)),
      reader_(openStateChannel(state_shm)),
      rate_hz_(control_rate_hz),
      wall_timeout_s_(wall_timeout_s),
      poll_step_s_(poll_step_s) {
  try {
    gate_ = std::make_unique<orchestrator::SimGate>(clock_name, wall_timeout_s);
  } catch (const std::exception& e) {
    throw RobotLinkError("simulator gate '" + clock_name + "': " + e.what());
  }
}

GatedRobotLink::~GatedRobotLink() = default;

std::string GatedRobotLink::command(const std::string& line) {
  try {
    return gate_->command(socket_path_, line, 1.0 / rate_hz_);
  } catch (const orchestrator::OrchestratorError& e) {
    throw RobotLinkError(std::string("lost connection to ius-control: ") + e.what());
  }
}

std::optional<ipc::RobotStateSample> GatedRobotLink::latest() {
  return reader_->latest();
}

double GatedRobotLink::sampleTime(const ipc::RobotStateSample& sample) const {
  return static_cast<double>(sample.cycle) / rate_hz_;
}

void GatedRobotLink::advance(double dt_s) {
  try {
    gate_->runFor(dt_s);
  } catch (const orchestrator::OrchestratorError& e) {
    throw RobotLinkError(std::string("simulator gate: ") + e.what());
  }
}

double GatedRobotLink::simTime() const {
  return gate_->simTime();
}

}  // namespace ius::perception
