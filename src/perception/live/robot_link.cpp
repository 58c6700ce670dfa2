#include "perception/live/robot_link.hpp"

#include <chrono>
#include <thread>

#include "orchestrator/command_client.hpp"
#include "orchestrator/orchestrator_error.hpp"
#include "perception/live/live_error.hpp"

namespace ius::perception {

std::unique_ptr<ipc::RobotStateReader> openStateChannel(const std::string& state_shm) {
  try {
    return std::make_unique<ipc::RobotStateReader>(state_shm);
  } catch (const std::exception& e) {
    throw RobotLinkError("robot-state channel '" + state_shm + "': " + e.what());
  }
}

FreeRunningLink::FreeRunningLink(std::string socket_path, const std::string& state_shm,
                                 double command_timeout_s, double poll_step_s)
    : socket_path_(std::move(socket_path)),
      reader_(openStateChannel(state_shm)),
      command_timeout_s_(command_timeout_s),
      poll_step_s_(poll_step_s) {}

FreeRunningLink::~FreeRunningLink() = default;

std::string FreeRunningLink::command(const std::string& line) {
  try {
    return orchestrator::sendCommandLine(socket_path_, line, command_timeout_s_);
  } catch (const orchestrator::OrchestratorError& e) {
    throw RobotLinkError(std::string("lost connection to ius-control: ") + e.what());
  }
}

std::optional<ipc::RobotStateSample> FreeRunningLink::latest() {
  return reader_->latest();
}

double FreeRunningLink::sampleTime(const ipc::RobotStateSample& sample) const {
  return static_cast<double>(sample.monotonic_ns) * 1e-9;
}

void FreeRunningLink::advance(double dt_s) {
  std::this_thread::sleep_for(std::chrono::duration<double>(dt_s));
}

}  // namespace ius::perception
