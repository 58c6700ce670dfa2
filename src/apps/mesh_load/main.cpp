// ius-mesh-load: publishes a lab's own surface mesh on ius-control's mesh channel, in place of
// (or before) the perception process (issue 14 item 5):
//   ius-mesh-load FILE [--board DIR] [--mesh-shm NAME] [--scale S] [--translate X Y Z]
//                 [--duration S]
// FILE is PLY, STL (binary or ASCII) or OBJ (geometry/mesh_io.hpp), in any units: --scale turns
// them into metres (0.001 for mm), --translate then places the mesh in the robot's base frame.
// Before publishing, the mesh is welded with the board's scan.weld_tolerance_m and checked as
// ius-control will check it (validation, plausibility against the board, which names a likely
// unit error); a refused mesh is not published and the exit code is 1. The channel lives as
// long as its writer: the tool holds it until SIGINT/SIGTERM or --duration, and ius-control
// keeps the surface it swapped in after that.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <thread>
#include <vector>

#include "apps/control/surface_swap.hpp"
#include "board/board.hpp"
#include "common/board_path.hpp"
#include "common/command_line.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/mesh_plausibility.hpp"
#include "geometry/mesh_weld.hpp"
#include "ipc/mesh_channel.hpp"

namespace {

std::atomic<bool> g_stop{false};

void onSignal(int) {
  g_stop.store(true);
}

}  // namespace

int main(int argc, char** argv) {
  std::string file;
  std::string board_dir = ius::paths::defaultBoardDir().string();
  std::string mesh_shm;
  double scale = 1.0;
  std::vector<double> translate{0.0, 0.0, 0.0};
  double duration_s = 0.0;
  CLI::App app{"ius-mesh-load: publish a mesh file on ius-control's mesh channel", "ius-mesh-load"};
  app.add_option("file", file, "mesh file (.ply, .stl, .obj)")->required();
  app.add_option("--board", board_dir, "board directory")->capture_default_str();
  app.add_option("--mesh-shm", mesh_shm, "mesh channel (default /ius-<board>-mesh)");
  app.add_option("--scale", scale, "multiply coordinates by S first (0.001: mm to m)")
      ->check(ius::cli::positiveNumber());
  app.add_option("--translate", translate, "then add X Y Z (m, base frame)")->expected(3);
  app.add_option("--duration", duration_s, "hold the channel S seconds (0: until a signal)")
      ->check(ius::cli::nonNegativeNumber());
  if (const auto exit = ius::cli::parse(app, argc, argv)) return *exit;

  try {
    const ius::board::Board board = ius::board::loadBoard(board_dir);
    ius::geometry::TriangleMesh mesh;
    if (auto error = ius::geometry::readMesh(file, mesh)) {
      std::fprintf(stderr, "ius-mesh-load: %s\n", error->c_str());
      return 1;
    }
    const Eigen::Vector3d offset(translate[0], translate[1], translate[2]);
    for (Eigen::Vector3d& v : mesh.vertices) v = scale * v + offset;
    const ius::geometry::WeldReport weld =
        ius::geometry::weldVertices(mesh, board.scan.weld_tolerance_m);
    ius::geometry::MeshPlausibilityFigures figures;
    if (auto error = ius::geometry::validateMesh(mesh)) {
      std::fprintf(stderr, "ius-mesh-load: %s: %s\n", file.c_str(), error->c_str());
      return 1;
    }
    if (auto refused = ius::geometry::checkPlausibility(
            mesh, ius::apps::plausibilityLimitsFromBoard(board), &figures)) {
      std::fprintf(stderr, "ius-mesh-load: %s refused: %s\n", file.c_str(), refused->c_str());
      return 1;
    }
    std::printf(
        "ius-mesh-load: %s: %zu vertices (%zu welded), %zu triangles, extent %.4f m, %zu boundary "
        "and %zu non-manifold edges, %zu components\n",
        file.c_str(), mesh.vertices.size(), weld.merged_vertices, mesh.triangles.size(),
        figures.extent_m, figures.boundary_edges, figures.non_manifold_edges, figures.components);
    const std::string name = mesh_shm.empty() ? "/ius-" + board.name + "-mesh" : mesh_shm;
    ius::ipc::MeshWriter writer(name);
    if (auto error = writer.publish(mesh)) {
      std::fprintf(stderr, "ius-mesh-load: publish on %s: %s\n", name.c_str(), error->c_str());
      return 1;
    }
    std::printf("ius-mesh-load: published version %llu on %s; holding it until a signal\n",
                static_cast<unsigned long long>(writer.lastVersion()), name.c_str());
    std::fflush(stdout);
    std::signal(SIGINT, onSignal);
    std::signal(SIGTERM, onSignal);
    const auto start = std::chrono::steady_clock::now();
    while (!g_stop.load()) {
      if (duration_s > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
              duration_s) {
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ius-mesh-load: %s\n", error.what());
    return 1;
  }
  return 0;
}
