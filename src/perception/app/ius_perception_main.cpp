// ius-perception: localises the phantom's plane, orbits the camera, fuses the frames to the
// tissue mesh, saves it as PLY and publishes it through the shared-memory mesh channel that
// ius-control ingests.
//
// Live mode (the procedure on the arm, the same on every board):
//   ius-perception --control-socket PATH --state-shm NAME [--sim-gate CLOCK] --out-dir DIR
//                  [--board DIR] [--views 12] [--voxel-mm 1] [--budget 100000] [--seed 1]
//                  [--mesh-shm NAME] [--no-publish] [--once] [--no-carve] [--max-depth-m 0.8]
// moves the arm through ius-control's command socket (move_joints, timed within its move check),
// takes each frame's pose from the robot-state channel at the frame's time, and writes
// DIR/mesh.ply, DIR/plane.json and DIR/perception.txt (docs/run-folder.md). Frames are
// rendered (camera source sim: at the robot-state pose) or captured (v4l2). --sim-gate: time
// passes only through the simulator's gate (deterministic for a seed). stdout carries
// `progress <phase> <pct> <text>` lines (phase: localise, reconstruct, publish) as each step
// ends; a failure prints `error <phase>: <cause>` and exits 1 with the arm at rest.
//
// Planned mode (no --control-socket): renders frames at the PLANNED joint poses in-process
// (sim camera source only; other sources are refused with exit 1):
//   ius-perception [--board DIR] [--out mesh.ply] [--views 12] ... [--once]
// --out writes a coloured PLY (x y z, red green blue) when the camera gave colour.
//
// --board defaults to $IUS_BOARD, else the build tree's boards/sim or, installed,
// /etc/ius/boards/sim. --help exits 0, a bad argument (`--views abc`) 2. After publishing it
// keeps the channel up until SIGINT/SIGTERM (the channel's creator unlinks it on exit), unless
// --once.
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "apps/checks/startup_checks.hpp"
#include "board/board.hpp"
#include "common/board_path.hpp"
#include "common/command_line.hpp"
#include "control/model/model_builder.hpp"
#include "geometry/ply_io.hpp"
#include "ipc/mesh_channel.hpp"
#include "perception/fusion/coloured_mesh.hpp"
#include "perception/live/gated_robot_link.hpp"
#include "perception/live/live_error.hpp"
#include "perception/live/live_outputs.hpp"
#include "perception/live/live_scan.hpp"
#include "perception/live/robot_link.hpp"
#include "perception/live/sim_frame_capture.hpp"
#include "perception/live/v4l2_frame_capture.hpp"
#include "perception/pipeline/sim_scan.hpp"
#include "perception/scene/sim_scene.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

void holdChannelUntilSignal() {
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  std::cout << "holding the mesh channel until SIGINT/SIGTERM\n" << std::flush;
  while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
}

struct LiveArgs {
  std::string control_socket, state_shm, sim_gate, out_dir;
};

void printProgress(const std::string& phase, int pct, const std::string& text) {
  std::printf("progress %s %d %s\n", phase.c_str(), pct, text.c_str());
  std::fflush(stdout);
}

std::unique_ptr<ius::perception::RobotLink> makeLink(const LiveArgs& a, double rate_hz) {
  if (!a.sim_gate.empty()) {
    return std::make_unique<ius::perception::GatedRobotLink>(a.control_socket, a.state_shm,
                                                             a.sim_gate, rate_hz);
  }
  return std::make_unique<ius::perception::FreeRunningLink>(a.control_socket, a.state_shm);
}

int runLive(const ius::board::Board& board, const LiveArgs& a,
            const ius::perception::LiveScanOptions& options, bool publish, bool once,
            const std::string& mesh_shm) {
  using namespace ius;
  using perception::LiveScanError;
  std::string phase = "localise";
  try {
    const model::Model robot = model::buildModel(board);
    std::unique_ptr<perception::RobotLink> link = makeLink(a, board.control.rate_hz);
    perception::StateHistory history;
    perception::ArmMotion arm(*link, history, board, robot);
    // The camera: rendered on the sim board (the ground truth is then known), else V4L2.
    std::unique_ptr<perception::SimScene> scene;
    std::unique_ptr<perception::FrameCapture> camera;
    if (board.camera && board.camera->source == "sim") {
      scene =
          std::make_unique<perception::SimScene>(perception::simWorkCell(board, options.work_cell));
      camera = std::make_unique<perception::SimFrameCapture>(*scene, board, robot, history);
    } else if (board.camera && board.camera->source == "v4l2") {
      camera = std::make_unique<perception::V4l2FrameCapture>(board);
    } else {
      throw LiveScanError("localise", "board '" + board.name + "' camera source '" +
                                          (board.camera ? board.camera->source : "none") +
                                          "' is neither sim nor v4l2");
    }
    const perception::LiveScanResult scan =
        perception::runLiveScan(board, robot, arm, *camera, options, printProgress, scene.get());
    phase = "publish";
    std::string published;
    if (publish) {
      const std::string name = mesh_shm.empty() ? "/ius-" + board.name + "-mesh" : mesh_shm;
      static std::unique_ptr<ipc::MeshWriter> writer;  // lives until exit: it owns the channel
      writer = std::make_unique<ipc::MeshWriter>(name);
      if (const auto error = writer->publish(scan.mesh)) {
        throw LiveScanError("publish", "mesh channel '" + name + "': " + *error);
      }
      published =
          "published mesh version " + std::to_string(writer->lastVersion()) + " on " + name + "\n";
      printProgress("publish", 50,
                    "mesh version " + std::to_string(writer->lastVersion()) + " on " + name);
    }
    if (const auto error = perception::writeLiveOutputs(scan, a.out_dir, published)) {
      throw LiveScanError("publish", *error);
    }
    std::cout << scan.report() << published;
    printProgress("publish", 100, "wrote " + a.out_dir + "/mesh.ply, plane.json, perception.txt");
    if (publish && !once) holdChannelUntilSignal();
    return 0;
  } catch (const LiveScanError& e) {
    std::printf("error %s: %s\n", e.phase().c_str(), e.what());
    std::fflush(stdout);
    std::cerr << "ius-perception: error " << e.phase() << ": " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::printf("error %s: %s\n", phase.c_str(), e.what());
    std::fflush(stdout);
    std::cerr << "ius-perception: error " << phase << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ius;
  std::string board_dir = paths::defaultBoardDir().string();
  std::string out, mesh_shm;
  bool no_publish = false, once = false;
  perception::SimScanOptions options;
  LiveArgs live;
  double voxel_mm = options.tsdf.voxel_m * 1e3;
  CLI::App app{
      "ius-perception: localises the phantom's plane, orbits the camera, fuses the frames to the "
      "tissue mesh and publishes it to ius-control (live through ius-control with "
      "--control-socket, else at the planned poses, sim camera source only)"};
  app.add_option("--board", board_dir, "board directory ($IUS_BOARD overrides the default)")
      ->capture_default_str();
  auto* socket_option = app.add_option("--control-socket", live.control_socket,
                                       "live mode: ius-control's command socket");
  app.add_option("--state-shm", live.state_shm, "live mode: ius-control's robot-state channel")
      ->needs(socket_option);
  app.add_option("--sim-gate", live.sim_gate,
                 "live mode: advance simulated time only through this clock's gate")
      ->needs(socket_option);
  app.add_option("--out-dir", live.out_dir,
                 "live mode: run folder for mesh.ply, plane.json, perception.txt")
      ->needs(socket_option);
  app.add_option("--out", out, "also write the mesh as PLY here");
  app.add_option("--views", options.views.views, "camera views on the orbit")
      ->check(ius::cli::positiveNumber())
      ->capture_default_str();
  app.add_option("--voxel-mm", voxel_mm, "TSDF voxel size in mm (truncation: 4 voxels)")
      ->check(ius::cli::positiveNumber())
      ->capture_default_str();
  app.add_option("--budget", options.triangle_budget, "triangle budget of the published mesh")
      ->check(ius::cli::positiveNumber())
      ->capture_default_str();
  app.add_option("--seed", options.seed, "sensor noise seed")->capture_default_str();
  app.add_option("--mesh-shm", mesh_shm, "mesh channel (default /ius-<board>-mesh)");
  bool no_carve = false;
  app.add_flag("--no-carve", no_carve,
               "do not carve free space in front of the surface (band-only TSDF update)");
  app.add_option("--max-depth-m", options.tsdf.max_depth_m,
                 "depth cut-off: farther depth is not fused (0 = none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--no-publish", no_publish, "do not publish the mesh");
  app.add_flag("--once", once, "exit after publishing instead of keeping the channel up");
  bool check = false;
  app.add_flag("--check", check, "run the start-up checks, print each, exit non-zero on a failure");
  if (const auto exit = cli::parse(app, argc, argv)) return *exit;
  if (!live.control_socket.empty() && (live.state_shm.empty() || live.out_dir.empty())) {
    std::cerr << "ius-perception: --control-socket needs --state-shm and --out-dir\n";
    return 2;
  }
  const auto checks = apps::runStartupChecks(board_dir, apps::ProcessKind::kPerception);
  if (check) return apps::printStartupChecks(checks, stdout);
  if (!apps::startupChecksPassed(checks)) {
    apps::printStartupChecks(checks, stderr);
    std::cerr << "ius-perception: refusing to start: a start-up check failed\n";
    return 1;
  }
  const bool publish = !no_publish;
  options.tsdf.voxel_m = voxel_mm * 1e-3;
  options.tsdf.carve_free_space = !no_carve;
  // Truncation follows the voxel (4 voxels), as in the default 1 mm / 4 mm.
  options.tsdf.truncation_m = 4.0 * options.tsdf.voxel_m;
  try {
    const board::Board board = board::loadBoard(board_dir);
    if (!live.control_socket.empty()) {
      perception::LiveScanOptions live_options;
      live_options.work_cell = options.work_cell;
      live_options.views = options.views;
      live_options.tsdf = options.tsdf;
      live_options.triangle_budget = options.triangle_budget;
      live_options.seed = options.seed;
      return runLive(board, live, live_options, publish, once, mesh_shm);
    }
    if (!board.camera || board.camera->source != "sim") {
      std::cerr << "ius-perception: board '" << board.name << "' camera source is '"
                << (board.camera ? board.camera->source : std::string("none"))
                << "'; without --control-socket only the sim source runs (at the planned "
                   "poses); live mode moves the arm through ius-control\n";
      return 1;
    }
    const perception::SimScanResult scan = perception::runSimScan(board, options);
    std::cout << scan.report();
    if (!out.empty()) {
      // Coloured when the camera gave colour (perception's own writer; geometry's PLY reader
      // reads it back as a plain mesh).
      const auto error = scan.mesh_rgb.empty()
                             ? geometry::writePly(scan.mesh, out)
                             : perception::writeColouredPly(scan.mesh, scan.mesh_rgb, out);
      if (error) {
        std::cerr << "ius-perception: " << *error << "\n";
        return 1;
      }
      std::cout << "wrote " << out << "\n";
    }
    if (!publish) return 0;
    const std::string name = mesh_shm.empty() ? "/ius-" + board.name + "-mesh" : mesh_shm;
    ipc::MeshWriter writer(name);
    if (const auto error = writer.publish(scan.mesh)) {
      std::cerr << "ius-perception: mesh channel '" << name << "': " << *error << "\n";
      return 1;
    }
    std::cout << "published mesh version " << writer.lastVersion() << " on " << name << "\n";
    if (once) return 0;
    holdChannelUntilSignal();
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ius-perception: " << e.what() << "\n";
    return 1;
  }
}
