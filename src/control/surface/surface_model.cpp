#include "control/surface/surface_model.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <time.h>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <thread>

#include "control/surface/closest_point.hpp"
#include "control/surface/orientation_field.hpp"
#include "control/surface/scan_region.hpp"
#include "geometry/loop_subdivision.hpp"
#include "geometry/mesh_weld.hpp"

namespace ius::surface {

namespace {

std::atomic<std::uint64_t> g_next_model_id{1};

double threadCpuMs() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) * 1e3 + static_cast<double>(now.tv_nsec) * 1e-6;
}

double millisecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

double cornerAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

int treeDepth(const SurfaceBvh& bvh) {
  // Iterative, with the depth carried along: the tree may be deep for degenerate input.
  std::vector<std::pair<int, int>> pending{{0, 0}};
  int depth = 0;
  while (!pending.empty()) {
    const auto [node, level] = pending.back();
    pending.pop_back();
    depth = std::max(depth, level);
    const auto& bv = bvh.getBV(node);
    if (!bv.isLeaf()) {
      pending.emplace_back(bv.leftChild(), level + 1);
      pending.emplace_back(bv.rightChild(), level + 1);
    }
  }
  return depth;
}

// Depth, parents and leaves of FCL's tree (see SurfaceModel); sets `error` if the tree is too
// deep for the query stack.
void indexTree(const SurfaceBvh& bvh, std::size_t m, SurfaceModel& model, std::string& error) {
  model.bvh_depth = treeDepth(bvh);
  if (model.bvh_depth + 2 > QueryScratch::kStackCapacity) {
    error = "bvh: tree depth " + std::to_string(model.bvh_depth) +
            " exceeds the query stack capacity " + std::to_string(QueryScratch::kStackCapacity);
    return;
  }
  model.bvh_parent.assign(static_cast<std::size_t>(bvh.getNumBVs()), -1);
  model.triangle_leaf.assign(m, -1);
  for (int i = 0; i < bvh.getNumBVs(); ++i) {
    const auto& node = bvh.getBV(i);
    if (node.isLeaf()) {
      model.triangle_leaf[static_cast<std::size_t>(node.primitiveId())] = i;
    } else {
      model.bvh_parent[static_cast<std::size_t>(node.leftChild())] = i;
      model.bvh_parent[static_cast<std::size_t>(node.rightChild())] = i;
    }
  }
}

}  // namespace

SurfaceBuildResult buildSurfaceModel(geometry::TriangleMesh mesh,
                                     const SurfaceBuildParams& params) {
  SurfaceBuildResult result;
  const auto build_start = std::chrono::steady_clock::now();
  if (auto error = geometry::validateMesh(mesh, params.limits)) {
    result.error = "mesh: " + *error;
    return result;
  }
  if (!(params.orientation_smoothing_m >= 0.0) || !std::isfinite(params.orientation_smoothing_m)) {
    result.error = "orientation_smoothing_m = " + std::to_string(params.orientation_smoothing_m) +
                   ": expected a finite value >= 0";
    return result;
  }
  if (!(params.weld_tolerance_m >= 0.0) || !std::isfinite(params.weld_tolerance_m)) {
    result.error = "weld_tolerance_m = " + std::to_string(params.weld_tolerance_m) +
                   ": expected a finite value >= 0";
    return result;
  }
  if (!(params.smooth_max_edge_m >= 0.0) || !std::isfinite(params.smooth_max_edge_m)) {
    result.error = "smooth_max_edge_m = " + std::to_string(params.smooth_max_edge_m) +
                   ": expected a finite value >= 0";
    return result;
  }
  {
    const FaceFootprint& face = params.orientation_face;
    const char* bad = !(face.length_m >= 0.0) || !std::isfinite(face.length_m) ? "length_m"
                      : !(face.width_m >= 0.0) || !std::isfinite(face.width_m) ? "width_m"
                      : !(face.depth_m >= 0.0) || !std::isfinite(face.depth_m) ? "depth_m"
                      : !face.length_direction.allFinite() || face.length_direction.norm() < 1e-9
                          ? "length_direction"
                          : nullptr;
    if (bad) {
      result.error = std::string("orientation_face.") + bad +
                     ": expected finite sizes >= 0 and a non-zero direction";
      return result;
    }
  }
  SurfaceModel::Preparation preparation;
  std::optional<geometry::TriangleMesh> tissue_mesh;  // see orientation_face below
  try {
    preparation.input_triangles = mesh.triangles.size();
    if (params.weld_tolerance_m > 0.0) {
      const geometry::WeldReport weld = geometry::weldVertices(mesh, params.weld_tolerance_m);
      preparation.welded_vertices = weld.merged_vertices;
      preparation.welded_triangles = weld.collapsed_triangles + weld.duplicate_triangles;
      if (auto error = geometry::validateMesh(mesh, params.limits)) {
        result.error = "mesh after the weld (tolerance " + std::to_string(params.weld_tolerance_m) +
                       " m): " + *error;
        return result;
      }
    }
    preparation.facing = params.region_facing.value_or(Eigen::Vector3d::UnitZ());
    ScanRegionParams region_params;
    region_params.origin = params.chart.origin;
    region_params.facing = params.region_facing;
    region_params.radius_m = params.region_radius_m;
    region_params.max_angle_deg = params.region_max_angle_deg;
    if (std::isfinite(params.region_radius_m) || params.region_max_angle_deg < 180.0) {
      ScanRegion region;
      if (auto error = cutScanRegion(mesh, region_params, region)) {
        result.error = *error;
        return result;
      }
      preparation.region_dropped = region.dropped_triangles;
      preparation.facing = region.facing;
      mesh = std::move(region.mesh);
    }
    // The face-averaged orientation field averages the exact mesh the probe touches: keep it
    // when the envelope or the subdivision replaces it below.
    if (params.orientation_face.enabled() &&
        params.orientation_face.model == FaceFootprint::Model::kResting &&
        (params.envelope || params.smooth_max_edge_m > 0.0)) {
      tissue_mesh = mesh;
    }
    if (params.envelope) {
      const Eigen::Vector3d facing = preparation.facing;
      geometry::TriangleMesh envelope;
      if (auto error =
              buildEnvelope(mesh, facing, params.chart.s1_direction, *params.envelope, envelope)) {
        result.error = *error;
        return result;
      }
      mesh = std::move(envelope);
      preparation.envelope = true;
      if (auto error = geometry::validateMesh(mesh, params.limits)) {
        result.error = "mesh of the envelope: " + *error;
        return result;
      }
    }
    if (params.smooth_max_edge_m > 0.0) {
      mesh = geometry::subdivideToEdgeLength(std::move(mesh), params.smooth_max_edge_m, 3,
                                             params.limits.max_triangles,
                                             &preparation.subdivision_levels);
      if (auto error = geometry::validateMesh(mesh, params.limits)) {
        result.error = "mesh after the subdivision: " + *error;
        return result;
      }
    }
  } catch (const std::exception& error) {
    result.error = std::string("out of resources while preparing the mesh: ") + error.what();
    return result;
  }
  try {
    const double main_cpu_start = threadCpuMs();
    auto model = std::make_shared<SurfaceModel>();
    model->id = g_next_model_id.fetch_add(1);
    const std::size_t n = mesh.vertices.size();
    const std::size_t m = mesh.triangles.size();

    // The FCL tree and its index for the RT query need only the validated mesh: build them on
    // a second thread while this one computes the normals, the adjacency and the chart.
    auto bvh = std::make_shared<SurfaceBvh>();
    bool bvh_ok = false;
    std::string tree_error;
    double bvh_ms = 0.0, bvh_cpu_ms = 0.0;
    SurfaceModel& target = *model;
    std::thread bvh_thread([&mesh, &bvh, &bvh_ok, &tree_error, &bvh_ms, &bvh_cpu_ms, &target, m,
                            n] {
      const auto bvh_start = std::chrono::steady_clock::now();
      const double cpu_start = threadCpuMs();
      try {
        std::vector<fcl::Triangle> triangles;
        triangles.reserve(m);
        for (const auto& tri : mesh.triangles) {
          triangles.emplace_back(static_cast<std::size_t>(tri[0]), static_cast<std::size_t>(tri[1]),
                                 static_cast<std::size_t>(tri[2]));
        }
        bvh_ok = bvh->beginModel(static_cast<int>(m), static_cast<int>(n)) == fcl::BVH_OK &&
                 bvh->addSubModel(mesh.vertices, triangles) == fcl::BVH_OK &&
                 bvh->endModel() == fcl::BVH_OK;
        if (bvh_ok) indexTree(*bvh, m, target, tree_error);
      } catch (const std::exception&) {
        bvh_ok = false;  // out of memory: reported as a failed build
      }
      bvh_ms = millisecondsSince(bvh_start);
      bvh_cpu_ms = threadCpuMs() - cpu_start;
    });
    // Joins the tree thread on every way out of this scope (early error returns, exceptions).
    struct Joiner {
      std::thread& thread;
      ~Joiner() {
        if (thread.joinable()) thread.join();
      }
    } joiner{bvh_thread};

    // Face normals and angle-weighted vertex normals.
    model->face_normals.resize(m);
    model->vertex_normals.assign(n, Eigen::Vector3d::Zero());
    double edge_length_sum = 0.0;
    for (std::size_t t = 0; t < m; ++t) {
      const Eigen::Vector3i& tri = mesh.triangles[t];
      const Eigen::Vector3d p[3] = {mesh.vertices[static_cast<std::size_t>(tri[0])],
                                    mesh.vertices[static_cast<std::size_t>(tri[1])],
                                    mesh.vertices[static_cast<std::size_t>(tri[2])]};
      const Eigen::Vector3d normal = (p[1] - p[0]).cross(p[2] - p[0]).normalized();
      model->face_normals[t] = normal;
      for (int k = 0; k < 3; ++k) {
        const double angle = cornerAngle(p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
        model->vertex_normals[static_cast<std::size_t>(tri[k])] += angle * normal;
        edge_length_sum += (p[(k + 1) % 3] - p[k]).norm();
      }
    }
    model->mean_edge_length = edge_length_sum / static_cast<double>(3 * m);
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Vector3d& normal = model->vertex_normals[i];
      if (normal.norm() < 1e-12) {
        result.error = "mesh: vertices[" + std::to_string(i) +
                       "] is used by no triangle or its normals cancel";
        return result;
      }
      normal.normalize();
    }

    // Undirected edges by sorting (key, triangle, slot): linear memory, no hashing.
    struct HalfEdge {
      std::uint64_t key;
      std::uint32_t triangle;
      std::uint32_t slot;
    };
    std::vector<HalfEdge> half_edges;
    half_edges.reserve(3 * m);
    for (std::size_t t = 0; t < m; ++t) {
      for (int k = 0; k < 3; ++k) {
        const auto a = static_cast<std::uint64_t>(mesh.triangles[t][k]);
        const auto b = static_cast<std::uint64_t>(mesh.triangles[t][(k + 1) % 3]);
        half_edges.push_back({(std::min(a, b) << 32) | std::max(a, b),
                              static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(k)});
      }
    }
    std::sort(half_edges.begin(), half_edges.end(),
              [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });
    model->triangle_edges.assign(m, Eigen::Vector3i::Constant(-1));
    for (std::size_t i = 0; i < half_edges.size();) {
      std::size_t j = i;
      Eigen::Vector3d sum = Eigen::Vector3d::Zero();
      const int edge = static_cast<int>(model->edge_normals.size());
      Eigen::Vector2i sides(-1, -1);
      while (j < half_edges.size() && half_edges[j].key == half_edges[i].key) {
        sum += model->face_normals[half_edges[j].triangle];
        model->triangle_edges[half_edges[j].triangle][static_cast<int>(half_edges[j].slot)] = edge;
        sides[j == i ? 0 : 1] = static_cast<int>(half_edges[j].triangle);
        ++j;
      }
      model->edge_triangles.push_back(sides);
      // Opposite faces folded onto each other cancel; fall back to the first face's normal.
      model->edge_normals.push_back(sum.norm() > 1e-12
                                        ? Eigen::Vector3d(sum.normalized())
                                        : model->face_normals[half_edges[i].triangle]);
      i = j;
    }

    // Triangles around each vertex (CSR), by counting then filling.
    model->vertex_triangle_offsets.assign(n + 1, 0);
    for (const Eigen::Vector3i& tri : mesh.triangles) {
      for (int k = 0; k < 3; ++k)
        ++model->vertex_triangle_offsets[static_cast<std::size_t>(tri[k]) + 1];
    }
    for (std::size_t v = 0; v < n; ++v) {
      model->vertex_triangle_offsets[v + 1] += model->vertex_triangle_offsets[v];
    }
    model->vertex_triangles.resize(3 * m);
    std::vector<int> fill(model->vertex_triangle_offsets.begin(),
                          model->vertex_triangle_offsets.end() - 1);
    for (std::size_t t = 0; t < m; ++t) {
      for (int k = 0; k < 3; ++k) {
        model->vertex_triangles[static_cast<std::size_t>(
            fill[static_cast<std::size_t>(mesh.triangles[t][k])]++)] = static_cast<int>(t);
      }
    }

    model->build_timings.normals_ms = millisecondsSince(build_start);
    // Chart.
    const auto chart_start = std::chrono::steady_clock::now();
    ChartParams chart_params = params.chart;
    // The chart projects along the region's facing direction, not the round-off of a mean.
    if (!chart_params.projection_normal &&
        (std::isfinite(params.region_radius_m) || params.region_max_angle_deg < 180.0)) {
      chart_params.projection_normal = preparation.facing;
    }
    const std::optional<std::string> chart_error = buildChart(mesh, chart_params, model->chart);
    if (chart_error) {
      result.error = "chart: " + *chart_error;
      return result;
    }
    {
      // What cannot be flattened cannot be scanned: the chart must be one-to-one where the
      // probe goes.
      std::size_t in_focus = 0, flipped = 0;
      for (std::size_t t = 0; t < m; ++t) {
        const Eigen::Vector3i& tri = mesh.triangles[t];
        const Eigen::Vector3d centroid = (mesh.vertices[static_cast<std::size_t>(tri[0])] +
                                          mesh.vertices[static_cast<std::size_t>(tri[1])] +
                                          mesh.vertices[static_cast<std::size_t>(tri[2])]) /
                                         3.0;
        if ((centroid - params.chart.origin).norm() > params.chart.focus_radius) continue;
        ++in_focus;
        flipped += chartDistortion(mesh, model->chart.s, static_cast<int>(t)).flipped ? 1 : 0;
      }
      if (in_focus > 0 && static_cast<double>(flipped) > params.max_flipped_fraction_in_focus *
                                                             static_cast<double>(in_focus)) {
        result.error = "chart: " + std::to_string(flipped) + " of " + std::to_string(in_focus) +
                       " triangles within focus_radius " +
                       std::to_string(params.chart.focus_radius) +
                       " m of the origin are flipped (max fraction " +
                       std::to_string(params.max_flipped_fraction_in_focus) +
                       "): the surface there folds over itself and cannot be charted; cut a "
                       "smaller region (region_radius_m, region_max_angle_deg)";
        return result;
      }
    }
    model->build_timings.chart_ms = millisecondsSince(chart_start);
    const auto orientation_start = std::chrono::steady_clock::now();
    model->orientation_normals = smoothOrientationNormals(mesh, model->chart, model->vertex_normals,
                                                          params.orientation_smoothing_m);
    model->orientation_smoothing_m = std::max(0.0, params.orientation_smoothing_m);
    model->build_timings.orientation_ms = millisecondsSince(orientation_start);
    model->build_timings.chart_cpu_ms = threadCpuMs() - main_cpu_start;
    bvh_thread.join();
    model->build_timings.bvh_cpu_ms = bvh_cpu_ms;
    model->build_timings.bvh_ms = bvh_ms;
    if (!bvh_ok) {
      result.error = "bvh: FCL could not build the BVHModel";
      return result;
    }
    if (!tree_error.empty()) {
      result.error = tree_error;
      return result;
    }
    model->bvh = std::move(bvh);
    for (const Eigen::Vector2i& sides : model->edge_triangles) {
      if (sides[1] < 0) ++preparation.boundary_edges;
    }
    {
      // Edges in three or more triangles: edge_triangles keeps two, so count the half-edges.
      std::vector<int> uses(model->edge_triangles.size(), 0);
      for (const Eigen::Vector3i& edges : model->triangle_edges) {
        for (int k = 0; k < 3; ++k) ++uses[static_cast<std::size_t>(edges[k])];
      }
      for (const int u : uses) preparation.non_manifold_edges += u >= 3 ? 1 : 0;
    }
    model->preparation = preparation;
    model->mesh = std::move(mesh);
    if (params.orientation_face.enabled()) {
      // The face-averaged field (orientation_field.hpp) from the Gaussian one.
      const auto face_start = std::chrono::steady_clock::now();
      if (params.orientation_face.model == FaceFootprint::Model::kArea) {
        model->orientation_normals = boxAveragedOrientationNormals(
            model->mesh, model->chart, model->orientation_normals, params.orientation_face);
      } else {
        // Closest points on the exact mesh, which is this model's own unless the preparation
        // replaced it (then a model of the kept copy, with no preparation of its own, charted
        // like this one).
        std::shared_ptr<const SurfaceModel> tissue;
        if (tissue_mesh) {
          SurfaceBuildParams exact;
          exact.limits = params.limits;
          exact.chart = chart_params;
          exact.max_flipped_fraction_in_focus = 1.0;  // only its closest points are used
          const SurfaceBuildResult built = buildSurfaceModel(std::move(*tissue_mesh), exact);
          if (!built.ok()) {
            result.error = "orientation_face: the exact mesh: " + built.error;
            return result;
          }
          tissue = built.model;
        }
        model->orientation_normals =
            faceAveragedOrientationNormals(model->mesh, model->chart, model->orientation_normals,
                                           tissue ? *tissue : *model, params.orientation_face);
      }
      model->build_timings.orientation_ms += millisecondsSince(face_start);
    }
    model->build_timings.total_ms = millisecondsSince(build_start);
    result.model = std::move(model);
  } catch (const std::exception& error) {
    result.error =
        std::string("out of resources while building the surface model: ") + error.what();
  }
  return result;
}

}  // namespace ius::surface
