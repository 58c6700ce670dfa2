#pragma once
// ius run's side of ius-control during a run: commands that change the arm go through the
// simulated clock's gate (SimGate::command: applied at a known control cycle, so a run is
// bit-identical for a seed), `status` is read without moving the clock, and waits run the
// clock in fixed steps until a condition holds. Every command reply is checked: anything but
// `ok` is a ControlRefused naming the command and ius-control's reason.
#include <functional>
#include <map>
#include <stdexcept>
#include <string>

#include "orchestrator/sim_gate.hpp"

namespace ius::orchestrator {

struct ControlRefused : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The key=value fields of a `status` reply.
class StatusLine {
 public:
  explicit StatusLine(const std::string& reply);
  bool has(const std::string& key) const { return fields_.count(key) != 0; }
  std::string text(const std::string& key) const;  // "" when absent
  double number(const std::string& key) const;     // NaN when absent or not a number
  const std::string& raw() const { return raw_; }

 private:
  std::string raw_;
  std::map<std::string, std::string> fields_;
};

class ControlLink {
 public:
  ControlLink(SimGate& gate, std::string socket_path, double period_s);

  // Sends a command through the gate; returns the `ok ...` reply, throws ControlRefused else.
  std::string command(const std::string& line);
  StatusLine status() const;
  double simTime() const { return gate_.simTime(); }
  void run(double dt_s) { gate_.runFor(dt_s); }

  // Runs the clock in steps of step_s until done(status) holds or the state leaves `normal`
  // (ControlRefused naming the state and safety) or timeout_s of simulated time pass
  // (ControlRefused naming `what`). `each_step` runs after every step (frames, progress).
  void runUntil(const std::string& what, const std::function<bool(const StatusLine&)>& done,
                double step_s, double timeout_s, const std::function<void()>& each_step = {});
  // The setpoint generator and any joint move have finished (status setpoints=0, and the
  // mode's move has ended).
  static bool idle(const StatusLine& status);

 private:
  SimGate& gate_;
  std::string socket_;
  double period_s_;
};

}  // namespace ius::orchestrator
