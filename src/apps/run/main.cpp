// ius: the lab's command. `ius run` runs the automated iUS procedure end to end (localise,
// reconstruct, publish, approach, image-guided contact, scan, retract, park), writes the run
// folder (runs/<date-time>/: board, mesh, plane, tracked ultrasound sequence and compounded
// volume, trajectories, forces, safety events, an HTML report) and streams the probe pose, the
// images and the mesh over OpenIGTLink for 3D Slicer. See src/orchestrator/run/procedure.hpp.
//
//   ius run [--board DIR] [--out DIR] [--seed N] [--phase all|perception|scan|report]
//           [--region rect:S1MIN,S2MIN,S1MAX,S2MAX | poly:S1,S2;...] [--pattern coverage|raster]
//           [--overlap F] [--speed M_S] [--views N] [--igtl-port P (-1: off)] [--bin-dir DIR]
//
// Exit status: 0 when every phase ran and every figure is within its bound, 1 otherwise (the
// phase and the cause are printed), 2 for bad arguments.
#include <unistd.h>

#include <cstdio>
#include <ctime>
#include <exception>
#include <string>

#include "common/board_path.hpp"
#include "common/command_line.hpp"
#include "orchestrator/run/procedure.hpp"

namespace {

std::string runFolderName() {
  const std::time_t now = std::time(nullptr);
  char name[32];
  std::strftime(name, sizeof(name), "runs/%Y%m%d-%H%M%S", std::localtime(&now));
  return name;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ius;
  orchestrator::ProcedureOptions options;
  options.board_dir = paths::defaultBoardDir().string();
  std::string out, bin_dir;
  CLI::App app{"ius: the automated robotic intraoperative ultrasound procedure", "ius"};
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "run the procedure (or one phase group of it)");
  run->add_option("--board", options.board_dir, "board directory ($IUS_BOARD overrides)")
      ->capture_default_str();
  run->add_option("--out", out,
                  "run folder (default runs/<date-time>; with --phase: an existing one)");
  run->add_option("--seed", options.seed, "sensor noise seed")->capture_default_str();
  run->add_option("--phase", options.phase, "all, or one phase group on an existing run folder")
      ->check(CLI::IsMember({"all", "perception", "localise", "reconstruct", "publish", "scan",
                             "approach", "contact", "retract", "park", "report"}))
      ->capture_default_str();
  run->add_option("--region", options.region, "scan region on the chart (default: the board's)");
  run->add_option("--pattern", options.pattern, "coverage or raster (default: the board's)")
      ->check(CLI::IsMember({"coverage", "raster"}));
  run->add_option("--overlap", options.overlap, "overlap of neighbouring sweeps, 0..0.9")
      ->check(CLI::Range(0.0, 0.9));
  run->add_option("--speed", options.speed_m_s, "scan speed, m/s")->check(cli::positiveNumber());
  run->add_option("--views", options.views, "camera views on the orbit")
      ->check(cli::positiveNumber())
      ->capture_default_str();
  run->add_option("--igtl-port", options.igtl_port, "OpenIGTLink server port (-1: none)")
      ->capture_default_str();
  run->add_option("--bin-dir", bin_dir, "where ius-sim, ius-control and ius-perception are");
  if (const auto exit = cli::parse(app, argc, argv)) return *exit;

  options.sim_binary = paths::siblingProgram("ius-sim", IUS_RUN_SIM_BIN).string();
  options.control_binary = paths::siblingProgram("ius-control", IUS_RUN_CONTROL_BIN).string();
  options.perception_binary =
      paths::siblingProgram("ius-perception", IUS_RUN_PERCEPTION_BIN).string();
  if (!bin_dir.empty()) {
    options.sim_binary = bin_dir + "/ius-sim";
    options.control_binary = bin_dir + "/ius-control";
    options.perception_binary = bin_dir + "/ius-perception";
  }
  options.report_script = paths::siblingProgram("ius-report", IUS_RUN_REPORT_SCRIPT).string();
  options.run_dir = out.empty() ? runFolderName() : out;
  for (int i = 0; i < argc; ++i) options.command_line += (i ? " " : "") + std::string(argv[i]);
  options.terminal = ::isatty(STDOUT_FILENO) != 0;
  try {
    return orchestrator::runProcedure(options, stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ius run: %s\n", e.what());
    return 1;
  }
}
