// Issue 14: the closed loop (ControlCore over the MuJoCo plant and the Winkler tissue, in
// lockstep: ClosedLoopRig) on the real human cortex cap (data/cortex/cortex_cap.ply, ICBM152,
// see its README) beside the brain dome and the plane: contact at d_d = -1 mm, hold, then the
// 2 x 20 mm raster at 10 mm/s (sim::procedure::holdAndRaster). The tissue touches the exact
// mesh; the controller's surface is the board's preparation of it (weld, scan region, Loop
// subdivision of facets over smooth_max_edge_m, orientation smoothing).
//   cortex_cap_d_rms_mm             |d - d_d| RMS over the raster (controller's surface)
//   cortex_cap_alignment_rms_deg    probe axis vs the tissue normal averaged over the face
//   cortex_cap_torque_step_vs_plane largest one-cycle torque change over the plane's
// and the same for the dome (dome_scan_*). The coarse cap (a 6 mm height-field resampling of the
// real cap, as a coarse depth scan gives it) is run too: cortex_cap_coarse_*.
#include <cmath>
#include <cstdio>
#include <memory>

#include "bench/bench_registry.hpp"
#include "board/board.hpp"
#include "geometry/ply_io.hpp"
#include "sim/procedure/coarse_scan.hpp"
#include "sim/procedure/scan_figures.hpp"

namespace {

using ius::procedure::ClosedLoopRig;
using ius::procedure::Phantom;
using ius::procedure::RigOptions;
using ius::procedure::ScanFigures;

ScanFigures run(const char* name, RigOptions options) {
  options.start_height_m = 0.005;

  ClosedLoopRig rig(options);
  const ScanFigures f = ius::procedure::holdAndRaster(rig);
  const auto& prep = rig.surface().preparation;
  std::fprintf(stderr,
               "# cortex_cap_bench %s: %zu controller triangles (%d subdivision levels, %zu "
               "outside the region), hold d RMS %.3f mm, raster d RMS %.3f mm (tissue %.3f), "
               "alignment %.2f deg, max torque step %.4f Nm, path %.1f mm, safety cycles %d%s%s\n",
               name, rig.surface().mesh.triangles.size(), prep.subdivision_levels,
               prep.region_dropped, f.hold.d_error_rms_m * 1e3, f.raster.d_error_rms_m * 1e3,
               f.raster.d_tissue_error_rms_m * 1e3, f.raster.alignment_rms_deg,
               f.raster.max_torque_step_nm, f.raster.path_m * 1e3, f.safety_events,
               f.ok() ? "" : ", ", f.error.c_str());
  return f;
}

}  // namespace

IUS_BENCH(cortex_cap_closed_loop) {
  (void)context;
  ius::geometry::TriangleMesh cap;
  const std::string path = std::string(IUS_CORTEX_DATA_DIR) + "/cortex_cap.ply";
  if (auto error = ius::geometry::readPly(path, cap)) {
    std::fprintf(stderr, "# cortex_cap_closed_loop skipped: %s\n", error->c_str());
    return;
  }
  RigOptions plane_options;
  plane_options.phantom = Phantom::kPlane;
  const ScanFigures plane = run("plane", plane_options);
  RigOptions dome_options;
  dome_options.phantom = Phantom::kDome;
  const ScanFigures dome = run("dome", dome_options);
  RigOptions cap_options = ius::procedure::cortexCapRigOptions(
      std::make_shared<const ius::geometry::TriangleMesh>(std::move(cap)));
  // The cap keeps the Gaussian orientation field: with the sim board's face-averaged one its
  // start (chosen on the Gaussian field) is tilted against the field and the contact trips the
  // probe-speed watch (tests/sim/test_cortex_closed_loop.cpp). The dome and plane use the board's.
  cap_options.adjust_board = [adjust = cap_options.adjust_board](ius::board::Board& board) {
    adjust(board);
    board.scan.orientation_face_length_m = 0.0;
  };
  const ScanFigures real = run("cortex cap", cap_options);
  RigOptions coarse_options = cap_options;
  coarse_options.controller_mesh = std::make_shared<const ius::geometry::TriangleMesh>(
      ius::procedure::heightFieldScan(*cap_options.phantom_mesh, 0.006));
  const ScanFigures coarse = run("coarse cortex cap", coarse_options);

  const double plane_step = plane.raster.max_torque_step_nm;
  ius::bench::report("cortex_cap_d_rms_mm", real.raster.d_error_rms_m * 1e3, "mm");
  ius::bench::report("cortex_cap_alignment_rms_deg", real.raster.alignment_rms_deg, "deg");
  ius::bench::report("cortex_cap_torque_step_vs_plane", real.raster.max_torque_step_nm / plane_step,
                     "x");
  // A run that stopped (a refused command or a safety stop) has no figures: NaN, not 0.
  const bool coarse_ran = coarse.ok() && coarse.safety_events == 0;
  const double nan = std::nan("");
  ius::bench::report("cortex_cap_coarse_d_rms_mm",
                     coarse_ran ? coarse.raster.d_error_rms_m * 1e3 : nan, "mm");
  ius::bench::report("cortex_cap_coarse_alignment_rms_deg",
                     coarse_ran ? coarse.raster.alignment_rms_deg : nan, "deg");
  ius::bench::report("cortex_cap_coarse_torque_step_vs_plane",
                     coarse_ran ? coarse.raster.max_torque_step_nm / plane_step : nan, "x");
  ius::bench::report("dome_scan_d_rms_mm", dome.raster.d_error_rms_m * 1e3, "mm");
  ius::bench::report("dome_scan_alignment_rms_deg", dome.raster.alignment_rms_deg, "deg");
  ius::bench::report("dome_scan_torque_step_vs_plane", dome.raster.max_torque_step_nm / plane_step,
                     "x");
}
