#pragma once
// SurfaceModel: everything the RT closest-point query needs about one mesh, built once off the
// RT path and immutable afterwards (share it as std::shared_ptr<const SurfaceModel>):
//   - the validated mesh (base frame, metres, triangles counter-clockwise from outside);
//   - normals: per-face unit normals; per-vertex angle-weighted normals (Baerentzen & Aanaes),
//     the vertex pseudo-normals (sign of d); per-edge pseudo-normals (sum of adjacent face
//     normals); and the orientation normals, which the query interpolates for the smooth normal
//     (the angle-weighted ones smoothed over the probe footprint, see orientation_field.hpp);
//   - the chart: per-vertex (s1, s2) and unit chart directions (see surface_chart.hpp);
//   - FCL's BVHModel<OBBRSS> over the triangles, which the RT query traverses itself.
// buildSurfaceModel() validates and returns either the model or a message naming the bad field.
// Before the build it prepares the mesh as the params ask (issue 14): welds vertices closer than
// weld_tolerance_m (an unwelded soup becomes a surface), cuts the region to be scanned out of it
// (scan_region.hpp: a closed or multi-sheet mesh becomes one open sheet facing the probe), and
// Loop-subdivides it until its mean edge is at most smooth_max_edge_m (a coarse scan becomes a
// smooth surface, loop_subdivision.hpp) or replaces it by the envelope a probe face rests on
// (envelope_surface.hpp). `mesh` in the model is the prepared mesh, which the
// exact query then runs on; `preparation` says what was done.
#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "control/surface/envelope_surface.hpp"
#include "control/surface/face_footprint.hpp"
#include "control/surface/surface_chart.hpp"
#include "geometry/triangle_mesh.hpp"

namespace fcl {
template <typename S>
class OBBRSS;
template <typename BV>
class BVHModel;
}  // namespace fcl

namespace ius::surface {

using SurfaceBvh = fcl::BVHModel<fcl::OBBRSS<double>>;

struct SurfaceModel {
  std::uint64_t id = 0;  // unique per build; query scratch uses it to drop a stale warm start
  geometry::TriangleMesh mesh;
  std::vector<Eigen::Vector3d> face_normals;    // unit, per triangle
  std::vector<Eigen::Vector3d> vertex_normals;  // unit, angle-weighted, per vertex
  std::vector<Eigen::Vector3d> edge_normals;    // unit pseudo-normal, per undirected edge
  // Unit, per vertex: interpolated for SurfacePoint::normal and the desired probe orientation.
  std::vector<Eigen::Vector3d> orientation_normals;
  double orientation_smoothing_m = 0.0;  // the sigma they were smoothed with (0: none)
  // Per triangle, the edge index of its local edges (v0 v1), (v1 v2), (v2 v0).
  std::vector<Eigen::Vector3i> triangle_edges;
  // Per edge, its two triangles (the second is -1 on the mesh boundary), and per vertex its
  // triangles (CSR: vertex_triangles[vertex_triangle_offsets[v] .. offsets[v + 1]]). The query
  // blends the neighbouring faces' derivatives with them where the closest point is on an edge
  // or a vertex.
  std::vector<Eigen::Vector2i> edge_triangles;
  std::vector<int> vertex_triangle_offsets;
  std::vector<int> vertex_triangles;
  SurfaceChart chart;
  // Model frame = base frame; leaves hold one triangle. The RT query reads its nodes (OBBs)
  // directly: with the query's frontier reuse a compact copy no longer paid for its 25 MB.
  std::shared_ptr<const SurfaceBvh> bvh;
  std::vector<int> bvh_parent;     // parent node of each node (-1 for the root)
  std::vector<int> triangle_leaf;  // leaf node holding each triangle
  int bvh_depth = 0;               // levels below the root (a lone root has depth 0)
  double mean_edge_length = 0.0;   // m
  struct Preparation {
    std::size_t input_triangles = 0;
    std::size_t welded_vertices = 0;   // merged into another vertex
    std::size_t welded_triangles = 0;  // dropped by the weld (collapsed or duplicate)
    std::size_t region_dropped = 0;    // triangles outside the scan region
    Eigen::Vector3d facing = Eigen::Vector3d::UnitZ();  // the region's facing direction
    int subdivision_levels = 0;
    bool envelope = false;               // the mesh is the region's envelope
    std::size_t boundary_edges = 0;      // of the prepared mesh
    std::size_t non_manifold_edges = 0;  // of the prepared mesh: edges in 3+ triangles
  } preparation;
  // Where the build time went (ms), for the ingest budget.
  // Wall times, and the CPU time of the main and tree threads. The tree thread (FCL build plus
  // the tree index) starts right after validation and runs in parallel with the normals
  // and the chart, so on an unloaded machine the wall time is about
  // max(normals + chart + orientation, bvh) (chart_cpu_ms also counts the normals).
  struct BuildTimings {
    double normals_ms = 0.0, chart_ms = 0.0, orientation_ms = 0.0, bvh_ms = 0.0, total_ms = 0.0;
    double chart_cpu_ms = 0.0, bvh_cpu_ms = 0.0;
  } build_timings;
};

struct SurfaceBuildParams {
  geometry::MeshLimits limits{};
  ChartParams chart{};
  // Gaussian sigma (m, along the surface) of the orientation normals; 0 keeps the mesh's own.
  double orientation_smoothing_m = 0.0;
  // Enabled: the orientation normals are then the exact mesh's normal averaged over this probe
  // face, starting from the Gaussian ones (faceAveragedOrientationNormals, orientation_field.hpp).
  FaceFootprint orientation_face{};
  // Preparation (see the header comment); the defaults leave the mesh as it is, except that a
  // closed mesh is always refused by the chart.
  double weld_tolerance_m = 0.0;  // 0: no weld
  // The scan region around chart.origin: within region_radius_m, normals within
  // region_max_angle_deg of region_facing (if given, else the mean normal at the origin).
  double region_radius_m = std::numeric_limits<double>::infinity();
  double region_max_angle_deg = 180.0;
  std::optional<Eigen::Vector3d> region_facing;
  double smooth_max_edge_m = 0.0;  // 0: no subdivision
  // If set, the controller's surface is the envelope of the region a probe face rests on
  // (envelope_surface.hpp: folds narrower than the face bridged, smooth), built after the cut.
  std::optional<EnvelopeParams> envelope;
  // The chart is refused when more than this fraction of the triangles within
  // chart.focus_radius of the origin is flipped: what cannot be flattened cannot be scanned.
  double max_flipped_fraction_in_focus = 0.01;
};

struct SurfaceBuildResult {
  std::shared_ptr<const SurfaceModel> model;  // null on failure
  std::string error;                          // empty on success
  bool ok() const { return model != nullptr; }
};

// Off the RT path (allocates; ~0.5-1 s for 100k triangles, see build_timings). Never throws for bad
// input.
SurfaceBuildResult buildSurfaceModel(geometry::TriangleMesh mesh,
                                     const SurfaceBuildParams& params = {});

}  // namespace ius::surface
