#pragma once
// The one error a live scan ends with: the phase it failed in (localise, reconstruct, publish)
// and the cause, as ius-perception prints it (`error <phase>: <cause>`).
#include <stdexcept>
#include <string>

namespace ius::perception {

class LiveScanError : public std::runtime_error {
 public:
  LiveScanError(std::string phase, const std::string& cause)
      : std::runtime_error(cause), phase_(std::move(phase)) {}
  const std::string& phase() const { return phase_; }

 private:
  std::string phase_;
};

// A lost or failed link to ius-control (socket or robot-state channel): the phase is added by
// whoever catches it.
class RobotLinkError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace ius::perception
