// lockstep_speed_* (issue 13 item 5): how fast ius-sim and ius-control run in lockstep on the
// simulated clock, as simulated seconds per wall second over 20 s of simulated time after the
// start: holding (ungated and gated, the gate as `ius run` uses it: heartbeat every 0.1 s) and
// during a 20 s move_joints to the board's posture. The processes are the built binaries with
// an ordinary (non-RT) control thread, as SimSession's tests run them.
#include <chrono>
#include <cstdio>
#include <exception>
#include <sstream>
#include <string>

#include "bench/bench_registry.hpp"
#include "common/board_path.hpp"
#include "orchestrator/sim_session.hpp"

namespace {

constexpr double kWarmup_s = 0.5;
constexpr double kMeasured_s = 20.0;

double wallS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

ius::orchestrator::SimSessionOptions sessionOptions(const ius::bench::Context& context,
                                                    bool gated) {
  ius::orchestrator::SimSessionOptions options;
  options.sim_binary = ius::paths::siblingProgram("ius-sim", IUS_LOCKSTEP_SIM_BIN).string();
  options.control_binary =
      ius::paths::siblingProgram("ius-control", IUS_LOCKSTEP_CONTROL_BIN).string();
  options.board_dir = context.board.directory.string();
  options.duration_s = kWarmup_s + kMeasured_s + 1.0;
  options.gated = gated;
  options.control_period_s = 1.0 / context.board.control.rate_hz;
  return options;
}

std::string moveLine(const ius::board::Board& board, double duration_s) {
  std::ostringstream line;
  line.precision(9);
  line << "move_joints";
  for (int i = 0; i < 7; ++i) line << " " << board.gains.nullspace.posture[i];
  line << ' ' << duration_s;
  return line.str();
}

// Simulated s per wall s over kMeasured_s after the commands; `name`_* figures.
void measure(const ius::bench::Context& context, const char* name, bool gated, bool move) {
  try {
    ius::orchestrator::SimSession session(sessionOptions(context, gated));
    std::vector<std::string> script{"reset", "hold"};
    if (move) script.push_back(moveLine(context.board, 20.0));
    const auto send = [&](const std::string& line) {
      return gated ? session.gate()->command(session.socketPath(), line,
                                             1.0 / context.board.control.rate_hz)
                   : session.sendCommand(line);
    };
    session.waitUntilSimTime(kWarmup_s);
    for (const std::string& line : script) {
      const std::string reply = send(line);
      if (reply.rfind("ok", 0) != 0) {
        std::fprintf(stderr, "# %s: %s refused: %s\n", name, line.c_str(), reply.c_str());
      }
    }
    const double sim0 = session.simTime(), wall0 = wallS();
    session.waitUntilSimTime(sim0 + kMeasured_s);
    const double speed = (session.simTime() - sim0) / (wallS() - wall0);
    const ius::orchestrator::SessionOutcome outcome = session.finish(120.0);
    const std::string prefix = std::string("lockstep_speed_") + name;
    ius::bench::report(prefix, speed, "x");
    // The end posture, to compare runs before and after a speed change.
    for (const char* figure : {"sim_wall_waiting_s", "sim_wall_advancing_s", "sim_wall_s"}) {
      if (outcome.sim.has(figure)) {
        std::fprintf(stderr, "# %s: %s %s\n", prefix.c_str(), figure,
                     outcome.sim.text(figure).c_str());
      }
    }
    if (outcome.sim.has("sim_q")) {
      std::fprintf(stderr, "# %s: sim_q %s\n", prefix.c_str(), outcome.sim.text("sim_q").c_str());
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "# lockstep_speed_%s: %s\n", name, error.what());
  }
}

}  // namespace

IUS_BENCH(lockstep_speed) {
  measure(context, "hold", false, false);
  measure(context, "hold_gated", true, false);
  measure(context, "move_joints", false, true);
}
