// ius-perception: localises the phantom's plane, orbits the camera, fuses the frames to the
// tissue mesh, saves it as PLY and publishes it through the shared-memory mesh channel that
// ius-control ingests.
//
//   ius-perception --board boards/sim --out mesh.ply [--views 12] [--voxel-mm 1]
//                  [--budget 100000] [--seed 1] [--mesh-shm /ius-sim-mesh] [--no-publish] [--once]
//
// Only the simulated source runs the whole procedure (the rendered frames come from the planned
// joint poses). After publishing it keeps the channel up until SIGINT/SIGTERM (the channel's
// creator unlinks it on exit), unless --once.
#include <csignal>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include "board/board.hpp"
#include "geometry/ply_io.hpp"
#include "ipc/mesh_channel.hpp"
#include "perception/pipeline/sim_scan.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) {
  g_stop = 1;
}

[[noreturn]] void usage(const std::string& error) {
  std::cerr << "ius-perception: " << error << "\n"
            << "usage: ius-perception --board DIR [--out mesh.ply] [--views N] [--voxel-mm V]\n"
            << "                      [--budget TRIANGLES] [--seed S] [--mesh-shm NAME]\n"
            << "                      [--no-publish] [--once]\n";
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace ius;
  std::string board_dir, out, mesh_shm;
  bool publish = true, once = false;
  perception::SimScanOptions options;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--board")
        board_dir = value();
      else if (a == "--out")
        out = value();
      else if (a == "--views")
        options.views.views = std::stoi(value());
      else if (a == "--voxel-mm")
        options.tsdf.voxel_m = std::stod(value()) * 1e-3;
      else if (a == "--budget")
        options.triangle_budget = std::stoi(value());
      else if (a == "--seed")
        options.seed = std::stoull(value());
      else if (a == "--mesh-shm")
        mesh_shm = value();
      else if (a == "--no-publish")
        publish = false;
      else if (a == "--once")
        once = true;
      else if (a == "--help" || a == "-h")
        usage("help");
      else
        usage("unknown argument '" + a + "'");
    } catch (const std::logic_error&) {
      usage(a + ": '" + argv[i] + "' is not a number");
    }
  }
  if (board_dir.empty()) usage("--board is required");
  if (options.views.views < 1) usage("--views must be >= 1");
  if (!(options.tsdf.voxel_m > 0.0)) usage("--voxel-mm must be positive");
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
      if (const auto error = geometry::writePly(scan.mesh, out)) {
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
