#pragma once
// One run of the simulated system as real processes: ius-sim (plant, drive and F/T emulators,
// owner of the simulated clock) and ius-control (lockstep on that clock) for one board, over
// virtual CAN buses in shared memory. Every name the two share (clock, bus prefix, mesh and
// state channels, command socket) is unique to the session, so sessions can run side by side.
// The constructor returns once both are ready; destruction kills what still runs and removes
// the session's temporary directory and shared memory.
//
// Gated (SimSessionOptions::gated): ius-sim runs with --gate and the session holds its clock
// through gate() (orchestrator/sim_gate.hpp): the clock stands at 0 s until the orchestrator
// runs it, and commands sent with gate()->command() take effect at a known simulated time, so a
// run is bit-identical. The constructor returns paused at 0 s with ius-control's first mesh (if
// ius-sim publishes one) already swapped in; the keepalive thread is off (the gate's heartbeat,
// a `status` while paused every gate_heartbeat_s of simulated time, replaces it);
// waitUntilSimTime() runs the gate; finish() stops the controller through the gate.
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "ipc/robot_state_channel.hpp"
#include "orchestrator/figures.hpp"
#include "orchestrator/process.hpp"
#include "orchestrator/scratch_space.hpp"
#include "orchestrator/sim_gate.hpp"

namespace ius::can {
class SharedClock;
}

namespace ius::orchestrator {

struct SimSessionOptions {
  std::string sim_binary;      // path of ius-sim
  std::string control_binary;  // path of ius-control
  std::string board_dir;
  double duration_s = 10.0;               // simulated seconds ius-sim runs before it ends
  std::vector<std::string> sim_args;      // appended to ius-sim's arguments
  std::vector<std::string> control_args;  // appended to ius-control's arguments
  double wait_timeout_s = 120.0;          // wall seconds for each start-up step and each wait
  // Run ius-control's RT thread as the board says (SCHED_FIFO, CPU, mlockall); false passes
  // --no-rt (an ordinary thread: tests on a shared machine).
  bool control_realtime = false;
  // The supervising client's heartbeat: `status` every keepalive_s of wall time while the
  // session runs (ius-control stops a surface motion whose supervisor fell silent). 0: none.
  double keepalive_s = 0.02;
  // finish() stops ius-control (SIGTERM: its category-1 stop) this much simulated time before
  // ius-sim's end, so the stop runs against a live plant.
  double stop_before_end_s = 0.6;
  // Hold ius-sim's clock (ius-sim --gate, see above).
  bool gated = false;
  double control_period_s = 0.001;  // the board's control period (gated commands step by it)
  double gate_heartbeat_s = 0.1;    // simulated s between the gate's `status` heartbeats
  // ius-control's --sim-lost-after when gated: the clock may stand at the gate this long.
  double gate_lost_after_s = 3600.0;
};

struct SessionOutcome {
  int sim_exit = -1;      // exit code; 128 + signal; -1 if it had to be killed
  int control_exit = -1;  // likewise (ius-control is stopped with SIGTERM once ius-sim ends)
  Figures sim;            // figures printed on stdout
  Figures control;
  std::string sim_stderr, control_stderr, control_stdout;
  double wall_s = 0.0;  // wall time from the session's start to both processes' end
};

class SimSession {
 public:
  // Starts ius-sim, waits for its "ready", starts ius-control, waits for its command socket.
  // Throws OrchestratorError naming the binary (and its stderr) if one fails to start, exits
  // early or is not ready within wait_timeout_s.
  explicit SimSession(SimSessionOptions options);
  ~SimSession();
  SimSession(const SimSession&) = delete;
  SimSession& operator=(const SimSession&) = delete;

  // Gated sessions: the hold on the clock; nullptr when not gated.
  SimGate* gate() { return gate_.get(); }

  // Simulated seconds since ius-sim's start.
  double simTime() const;
  // Returns once simTime() >= t_s (gated: runs the gate to t_s). Throws if a process ends first or
  // it takes longer than wait_timeout_s of wall time.
  void waitUntilSimTime(double t_s);
  // One line to ius-control's command socket; its reply line.
  std::string sendCommand(const std::string& line) const;
  // The newest sample of ius-control's robot-state channel (nullopt if none yet).
  std::optional<ipc::RobotStateSample> robotState() const;

  // Waits up to timeout_s for ius-sim to end (after its duration), stops ius-control, and
  // collects both exit codes, figures and outputs. Call once.
  SessionOutcome finish(double timeout_s = 300.0);

  // The processes, for fault injection (signals, kill -9).
  ChildProcess& control() { return control_; }
  ChildProcess& sim() { return sim_; }
  // Starts ius-control again (after it was killed or stopped), as the constructor did.
  void restartControl();
  // Ends the keepalive (a supervisor that fell silent).
  void stopKeepalive();

  const std::string& clockName() const { return clock_name_; }
  const std::string& socketPath() const { return socket_path_; }
  const std::string& stateShm() const { return state_shm_; }
  const std::string& meshShm() const { return mesh_shm_; }
  const std::string& dir() const { return scratch_.dir(); }

 private:
  // Throws naming the binary, its exit code and its stderr if either process has ended.
  void checkRunning(const std::string& context);
  void startControl();
  // Both processes have ended: their exit-independent outputs and figures, and the wall time.
  void collectOutputs(SessionOutcome& outcome) const;
  SessionOutcome finishGated(double timeout_s);

  ScratchSpace scratch_;  // first member: removed last, after the processes are gone
  SimSessionOptions options_;
  std::string clock_name_, bus_prefix_, mesh_shm_, state_shm_, socket_path_;
  double start_wall_s_ = 0.0;
  std::unique_ptr<can::SharedClock> clock_;
  ChildProcess sim_;
  ChildProcess control_;
  int control_starts_ = 0;
  std::unique_ptr<SimGate> gate_;
  std::atomic<bool> keepalive_stop_{false};
  std::thread keepalive_;
};

}  // namespace ius::orchestrator
