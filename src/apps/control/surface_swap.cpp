#include "apps/control/surface_swap.hpp"

#include <cmath>
#include <cstdio>

#include "control/surface/board_build_params.hpp"
#include "control/surface/surface_model.hpp"
#include "geometry/mesh_weld.hpp"

namespace ius::apps {

geometry::PlausibilityLimits plausibilityLimitsFromBoard(const board::Board& board) {
  geometry::PlausibilityLimits limits;
  const Eigen::Vector3d table_normal = board.limits.keep_out.normal;
  if (table_normal.allFinite() && table_normal.norm() > 1e-9) limits.up = table_normal.normalized();
  const Eigen::Vector3d low = board.limits.workspace_min, high = board.limits.workspace_max;
  if ((high.array() > low.array()).all()) limits.workspace = Eigen::AlignedBox3d(low, high);
  // The surface build cuts the scan region out of a closed mesh (issue 14), so a closed mesh is
  // no longer refused here; what still cannot be charted the build refuses, naming why.
  limits.refuse_closed = false;
  const double focus = board.scan.chart_focus_radius_m;
  if (std::isfinite(focus) && focus > 0.0) {
    limits.min_extent_m = focus;
    limits.min_area_m2 = 0.25 * M_PI * focus * focus;
  }
  return limits;
}

SurfaceSwap::SurfaceSwap(const board::Board& board, surface::SurfaceSlot& slot)
    : SurfaceSwap(board, slot, plausibilityLimitsFromBoard(board)) {}

SurfaceSwap::SurfaceSwap(const board::Board& board, surface::SurfaceSlot& slot,
                         const geometry::PlausibilityLimits& limits)
    : board_(board), slot_(slot), limits_(limits) {}

void SurfaceSwap::setLocalisedPlane(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal) {
  const std::lock_guard<std::mutex> lock(limits_mutex_);
  limits_.up = normal;  // checkPlausibility refuses a zero or non-finite up, naming it
  limits_.expected_centre = centre;
}

geometry::PlausibilityLimits SurfaceSwap::limits() const {
  const std::lock_guard<std::mutex> lock(limits_mutex_);
  return limits_;
}

std::optional<std::string> SurfaceSwap::checkPlausible(const geometry::TriangleMesh& mesh) const {
  // Checked as the build will see it: welded with the board's tolerance (an unwelded STL is a
  // surface after it; a soup that stays one is refused).
  if (board_.scan.weld_tolerance_m > 0.0) {
    geometry::TriangleMesh welded = mesh;
    const geometry::WeldReport weld = geometry::weldVertices(welded, board_.scan.weld_tolerance_m);
    if (auto refused = geometry::checkPlausibility(welded, limits())) {
      return *refused + " (after welding " + std::to_string(weld.merged_vertices) +
             " vertices with weld_tolerance_m " + std::to_string(board_.scan.weld_tolerance_m) +
             ")";
    }
    return std::nullopt;
  }
  return geometry::checkPlausibility(mesh, limits());
}

std::optional<std::string> SurfaceSwap::swapIn(const geometry::TriangleMesh& mesh) {
  if (mesh.vertices.empty()) return std::string("surface build: mesh: vertices is empty");
  // The chart origin: the vertex highest along up (the top of the phantom).
  const Eigen::Vector3d up = limits().up.normalized();
  Eigen::Vector3d top = mesh.vertices[0];
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (v.dot(up) > top.dot(up)) top = v;
  }
  surface::SurfaceBuildParams params = surface::buildParamsFromBoard(board_, top);
  params.region_facing = up;  // the scan region faces the localised plane's normal (or the table's)
  const surface::SurfaceBuildResult built = surface::buildSurfaceModel(mesh, params);
  if (!built.ok()) return "surface build: " + built.error;
  slot_.publish(built.model);
  const surface::SurfaceModel::Preparation& prep = built.model->preparation;
  std::fprintf(stderr,
               "ius-control: surface swapped in (%zu triangles in, %zu vertices welded, %zu "
               "outside the scan region, %d subdivision levels: %zu triangles with %zu boundary "
               "and %zu non-manifold edges; built in %.0f ms)\n",
               mesh.triangles.size(), prep.welded_vertices, prep.region_dropped,
               prep.subdivision_levels, built.model->mesh.triangles.size(), prep.boundary_edges,
               prep.non_manifold_edges, built.model->build_timings.total_ms);
  return std::nullopt;
}

void SurfaceSwap::attachTo(MeshIngestHooks& hooks) {
  hooks.check = [this](const geometry::TriangleMesh& mesh) { return checkPlausible(mesh); };
  hooks.try_swap_in = [this](const geometry::TriangleMesh& mesh) { return swapIn(mesh); };
}

}  // namespace ius::apps
