// control_step_overruns (issue 4 item 10): ius-sim paced to the wall clock (--realtime) and
// ius-control with its RT thread as the board says, 60 s at the board's rate, holding the arm.
// An overrun is a cycle whose own work (wake-up to command sent) took longer than half a period.
// These machines are shared, virtual and not PREEMPT_RT: the figure is what this kernel gives,
// printed beside the step-time tail that explains it.
#include <cstdio>
#include <exception>

#include "bench/bench_registry.hpp"
#include "common/board_path.hpp"
#include "orchestrator/sim_session.hpp"

IUS_BENCH(control_step_overruns) {
  constexpr double kMeasured_s = 60.0;
  ius::orchestrator::SimSessionOptions options;
  // Beside the installed ius-bench, or in the build tree.
  options.sim_binary = ius::paths::siblingProgram("ius-sim", IUS_SIM_BIN).string();
  options.control_binary = ius::paths::siblingProgram("ius-control", IUS_CONTROL_BIN).string();
  options.board_dir = context.board.directory.string();
  options.duration_s = kMeasured_s + 1.0;
  options.sim_args = {"--realtime"};
  options.control_realtime = true;
  try {
    ius::orchestrator::SimSession session(options);
    session.waitUntilSimTime(0.5);
    // The controller starts latched: the operator's reset, then hold.
    for (const char* line : {"reset", "hold"}) {
      const std::string reply = session.sendCommand(line);
      if (reply.rfind("ok", 0) != 0) {
        std::fprintf(stderr, "# control_step_overruns: %s refused: %s\n", line, reply.c_str());
      }
    }
    const ius::orchestrator::SessionOutcome outcome = session.finish(kMeasured_s + 120.0);
    const auto& c = outcome.control;
    ius::bench::report("control_step_overruns", c.number("overruns"), "count");
    ius::bench::report("control_step_cycles", c.number("cycles"), "count");
    ius::bench::report("control_step_time_p999_us", c.number("step_time_p999_us"), "us");
    ius::bench::report("control_step_time_max_us", c.number("step_time_max_us"), "us");
    ius::bench::report("control_step_run_wall_s", outcome.wall_s, "s");
  } catch (const std::exception& error) {
    std::fprintf(stderr, "# control_step_overruns: %s\n", error.what());
  }
}
