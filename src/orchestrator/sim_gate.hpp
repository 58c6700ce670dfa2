#pragma once
// Deterministic commands in simulated time: the orchestrator's hold on ius-sim's clock.
// `ius-sim --gate` creates the clock "<clock>_gate" (at 0 s: paused at the start) and never
// advances its clock from a control boundary at or past the gate's value. SimGate moves the
// gate and waits until both processes have caught up, so everything the orchestrator does while
// the clock is paused (a command, a phase change) lands at a known simulated time and a run is
// bit-identical for a seed.
//
// Times are simulated seconds since ius-sim's start (the clock starts at 1 s: time 0 would read
// as "never" in stamps), as SimSession::simTime(). With gates on control-period boundaries (the
// usual use, e.g. multiples of 1 ms) the clock stops exactly at the gate; a gate between two
// boundaries lets it run to the next boundary.
//
// Heartbeat: ius-control stops a surface motion whose supervisor fell silent for
// limits.input_age.command_s of the loop's clock. A paused clock ages nothing, but a long
// runTo() would: with setHeartbeat() runTo() advances in pieces of at most `every_s` and sends
// `status` on the command socket while paused between them (deterministic, like any command).
//
// Not thread-safe: one orchestrator thread drives the gate.
#include <cstdint>
#include <memory>
#include <string>

namespace ius::can {
class SharedClock;
}

namespace ius::orchestrator {

// The numbers a `status` reply carries that the gate needs (key=value fields of
// docs/command-protocol.md). Throws OrchestratorError naming the field when one is missing.
struct GateStatus {
  std::uint64_t queued = 0;   // commands the server has put into the RT queue
  std::uint64_t results = 0;  // command results the RT loop has answered
  std::uint64_t stops = 0;    // stop requests made
  static GateStatus parse(const std::string& status_line);
};

class SimGate {
 public:
  // Attaches to <clock>, <clock>_done and <clock>_gate (never creates them), waiting up to
  // wall_timeout_s for each; throws OrchestratorError naming the clock. wall_timeout_s also
  // bounds every later wait.
  SimGate(const std::string& clock_name, double wall_timeout_s);
  ~SimGate();
  SimGate(const SimGate&) = delete;
  SimGate& operator=(const SimGate&) = delete;

  double simTime() const;   // ius-sim's clock, s
  double gateTime() const;  // the gate, s
  double doneTime() const;  // the controller's last finished cycle, s (< 0: none yet)

  // Opens the gate to t_s and returns once the sim clock reached t_s and the controller's done
  // clock reached the clock (every cycle up to t_s has run; the RT loop waits for the next).
  // Never moves the gate back. Throws OrchestratorError on the wall timeout, naming the times.
  void runTo(double t_s);
  void runFor(double dt_s);

  // A command applied at the first control cycle after the current (paused) time: sends `line`
  // on its own connection while paused, waits (a second connection, `status`) until the
  // server's queued= count (stops= for `stop`) went up, then runs the clock one control period
  // at a time until the RT loop has answered (results=) and returns the reply line. A line the
  // server answers by itself (a parse error) returns at once; `status` is answered at once
  // without running the clock. Throws OrchestratorError on a wall timeout or a lost connection.
  std::string command(const std::string& socket_path, const std::string& line, double period_s);

  // `status` on `socket_path` while paused, every at most every_s of simulated time in runTo()
  // (every_s <= 0: off).
  void setHeartbeat(const std::string& socket_path, double every_s);

  // Opens the gate for good (the end of a run: the clock runs freely from here).
  void release();

  const std::string& clockName() const { return clock_name_; }

 private:
  void runToNs(std::int64_t target_ns);
  std::int64_t toNs(double t_s) const;

  std::string clock_name_;
  double timeout_s_;
  std::unique_ptr<can::SharedClock> clock_, done_, gate_;
  std::string heartbeat_socket_;
  std::int64_t heartbeat_ns_ = 0;
};

}  // namespace ius::orchestrator
