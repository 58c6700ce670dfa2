// ius-perception: localises the phantom's plane, orbits the camera, fuses the frames to the
// tissue mesh, saves it as PLY and publishes it through the shared-memory mesh channel that
// ius-control ingests.
//
//   ius-perception [--board DIR] [--out mesh.ply] [--views 12] [--voxel-mm 1]
//                  [--budget 100000] [--seed 1] [--mesh-shm /ius-sim-mesh] [--no-publish] [--once]
//                  [--no-carve] [--max-depth-m 0.8]
// --out writes a coloured PLY (x y z, red green blue) when the camera gave colour.
//
// --board defaults to $IUS_BOARD, else the build tree's boards/sim or, installed,
// /etc/ius/boards/sim. --help exits 0, a bad argument (`--views abc`) 2.
// Only the simulated source runs the whole procedure (the rendered frames come from the planned
// joint poses); a board with another camera source (rtbox: V4L2) is refused with exit 1, which
// is why the packaged unit is not enabled (deploy/docs/rt-box.md). After publishing it keeps the
// channel up until SIGINT/SIGTERM (the channel's creator unlinks it on exit), unless --once.
#include <csignal>
#include <iostream>
#include <string>
#include <thread>

#include "apps/checks/startup_checks.hpp"
#include "board/board.hpp"
#include "common/board_path.hpp"
#include "common/command_line.hpp"
#include "geometry/ply_io.hpp"
#include "ipc/mesh_channel.hpp"
#include "perception/fusion/coloured_mesh.hpp"
#include "perception/pipeline/sim_scan.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ius;
  std::string board_dir = paths::defaultBoardDir().string();
  std::string out, mesh_shm;
  bool no_publish = false, once = false;
  perception::SimScanOptions options;
  double voxel_mm = options.tsdf.voxel_m * 1e3;
  CLI::App app{
      "ius-perception: localises the phantom's plane, orbits the camera, fuses the frames to the "
      "tissue mesh and publishes it to ius-control (sim camera source only)"};
  app.add_option("--board", board_dir, "board directory ($IUS_BOARD overrides the default)")
      ->capture_default_str();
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
    if (!board.camera || board.camera->source != "sim") {
      std::cerr << "ius-perception: board '" << board.name << "' camera source is '"
                << (board.camera ? board.camera->source : std::string("none"))
                << "'; only the sim source runs the full procedure (V4L2 capture: "
                   "ius_camera's V4l2RgbdSource, with the moves through ius-control)\n";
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
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    std::cout << "holding the mesh channel until SIGINT/SIGTERM\n" << std::flush;
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ius-perception: " << e.what() << "\n";
    return 1;
  }
}
