// Surface query against its strongest exact peers, like for like (issue 15 item 1): the same
// mesh, the same query points, the same (single) thread, each method checked against brute force
// to 1e-9 m on a sample before it is timed. Two query sets: the coherent raster path the RT loop
// produces and random points in the bounding box plus 2 cm. Every method cold; those that take a
// warm start (ours: the scratch; Embree: the last triangle's distance as the radius; CGAL: the
// last answer as the hint) also warm. Each query is timed alone (the clock's own cost, measured
// first, is subtracted), so medians and p99 come from the same samples.
// Meshes: the 100k-triangle brain dome (the contract names) and the shipped real cortex
// (data/cortex/cortex_hemisphere.ply, names prefixed `cortex_`).
#include <malloc.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_registry.hpp"
#include "bench/peers/brute_force_closest_point.hpp"
#include "bench/peers/cgal_aabb_query.hpp"
#include "bench/peers/embree_point_query.hpp"
#include "bench/peers/fcl_point_query.hpp"
#include "bench/peers/query_sets.hpp"
#include "control/surface/closest_point.hpp"
#include "geometry/brain_dome.hpp"
#include "geometry/ply_io.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using ius::bench::peers::ClosestPointPeer;

double nsBetween(Clock::time_point start, Clock::time_point end) {
  return static_cast<double>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(end - start).count());
}

double clockOverheadNs() {
  std::vector<double> samples;
  for (int i = 0; i < 20000; ++i) {
    const auto start = Clock::now();
    const auto end = Clock::now();
    samples.push_back(nsBetween(start, end));
  }
  return ius::bench::median(samples);
}

double heapInUseBytes() {
  const struct mallinfo2 info = mallinfo2();
  return static_cast<double>(info.uordblks + info.hblkhd);
}

struct Timing {
  double median_ns = 0.0, p99_ns = 0.0;
};

Timing timeEach(const std::vector<Eigen::Vector3d>& points, double overhead_ns,
                const std::function<void(const Eigen::Vector3d&)>& query) {
  std::vector<double> samples;
  samples.reserve(points.size());
  for (const auto& p : points) {
    const auto start = Clock::now();
    query(p);
    const auto end = Clock::now();
    samples.push_back(std::max(0.0, nsBetween(start, end) - overhead_ns));
  }
  Timing timing;
  timing.p99_ns = ius::bench::percentile(samples, 0.99);
  timing.median_ns = ius::bench::median(samples);
  return timing;
}

// Largest |method distance - brute-force distance| over a sample of both query sets, on the
// points farther than `beyond` from the mesh.
double worstError(const ius::geometry::TriangleMesh& mesh,
                  const std::vector<Eigen::Vector3d>& sample, double beyond,
                  const std::function<double(const Eigen::Vector3d&)>& distance) {
  double worst = 0.0;
  for (const auto& p : sample) {
    const double reference = ius::bench::peers::bruteForceDistance(mesh, p);
    if (reference <= beyond) continue;
    worst = std::max(worst, std::abs(distance(p) - reference));
  }
  return worst;
}

struct MethodFigures {
  std::string prefix;  // "surface_query" for ours, else the peer's name + "_query"
  Timing path_warm, path_cold, random_cold, random_warm;
  bool has_warm = true;
};

void reportFigures(const std::string& mesh_prefix, const MethodFigures& f) {
  const std::string p = mesh_prefix + f.prefix;
  if (f.has_warm) {
    ius::bench::report(p + "_ns_median", f.path_warm.median_ns, "ns");
    ius::bench::report(p + "_ns_p99", f.path_warm.p99_ns, "ns");
  }
  ius::bench::report(p + "_cold_ns_median", f.path_cold.median_ns, "ns");
  ius::bench::report(p + "_cold_ns_p99", f.path_cold.p99_ns, "ns");
  ius::bench::report(p + "_random_ns_median", f.random_cold.median_ns, "ns");
  ius::bench::report(p + "_random_ns_p99", f.random_cold.p99_ns, "ns");
  if (f.has_warm) {
    ius::bench::report(p + "_random_warm_ns_median", f.random_warm.median_ns, "ns");
    ius::bench::report(p + "_random_warm_ns_p99", f.random_warm.p99_ns, "ns");
  }
}

void benchOneMesh(const std::string& mesh_prefix, const ius::geometry::TriangleMesh& input,
                  const ius::surface::SurfaceBuildParams& build) {
  const double heap_before = heapInUseBytes();
  const auto ingest_start = Clock::now();
  auto result = ius::surface::buildSurfaceModel(input, build);
  const double ingest_ms = nsBetween(ingest_start, Clock::now()) * 1e-6;
  if (!result.ok()) {
    std::fprintf(stderr, "# %ssurface build refused: %s\n", mesh_prefix.c_str(),
                 result.error.c_str());
    return;
  }
  const auto model = result.model;
  const double ingest_mb = (heapInUseBytes() - heap_before) / 1e6;
  // Every method works on the mesh the model holds (welded, cut to the scan region).
  const ius::geometry::TriangleMesh& mesh = model->mesh;
  std::fprintf(stderr, "# %smesh: %zu triangles in, %zu in the model\n", mesh_prefix.c_str(),
               input.triangles.size(), mesh.triangles.size());

  auto build_start = Clock::now();
  ius::bench::peers::EmbreePointQuery embree(mesh);
  const double embree_build_ms = nsBetween(build_start, Clock::now()) * 1e-6;
  build_start = Clock::now();
  ius::bench::peers::CgalAabbQuery cgal(mesh);
  const double cgal_build_ms = nsBetween(build_start, Clock::now()) * 1e-6;
  ius::bench::peers::FclPointQuery fcl(model->bvh);
  std::fprintf(stderr, "# %singest %.0f ms (%.0f MB held); embree build %.0f ms, cgal %.0f ms\n",
               mesh_prefix.c_str(), ingest_ms, ingest_mb, embree_build_ms, cgal_build_ms);
  if (mesh_prefix.empty()) {
    ius::bench::report("surface_ingest_mb_100k", ingest_mb, "MB");
    ius::bench::report("embree_build_ms_100k", embree_build_ms, "ms");
    ius::bench::report("cgal_build_ms_100k", cgal_build_ms, "ms");
  }

  const std::vector<Eigen::Vector3d> path = ius::bench::peers::rasterPath(mesh, 10000);
  const std::vector<Eigen::Vector3d> random =
      ius::bench::peers::randomPointsInGrownBox(mesh, 20000, 0.02, 15);
  std::vector<Eigen::Vector3d> check_sample;
  for (std::size_t i = 0; i < path.size(); i += path.size() / 60) check_sample.push_back(path[i]);
  for (std::size_t i = 0; i < 60; ++i) check_sample.push_back(random[i]);

  // Ours.
  ius::surface::QueryScratch scratch;
  ius::surface::SurfacePoint out;
  const auto ours_warm = [&](const Eigen::Vector3d& p) {
    ius::surface::closestPoint(*model, scratch, p, out);
    ius::bench::doNotOptimize(out.signed_distance);
  };
  const auto ours_cold = [&](const Eigen::Vector3d& p) {
    scratch.last_triangle = -1;
    ours_warm(p);
  };
  const double overhead_ns = clockOverheadNs();
  std::fprintf(stderr, "# clock overhead %.0f ns (subtracted)\n", overhead_ns);

  struct Peer {
    ClosestPointPeer* peer;
    int last = -1;
  };
  std::vector<Peer> peers{{&embree}, {&cgal}, {&fcl}};

  double ours_error = worstError(mesh, check_sample, 0.0, [&](const Eigen::Vector3d& p) {
    ours_cold(p);
    return std::abs(out.signed_distance);
  });
  std::fprintf(stderr, "# %ssurface_query max |error| vs brute force %.2g m\n", mesh_prefix.c_str(),
               ours_error);
  bool all_exact = ours_error <= 1e-9;
  for (auto& peer : peers) {
    const double beyond = peer.peer->exactBeyondDistance();
    const double error = worstError(mesh, check_sample, beyond, [&](const Eigen::Vector3d& p) {
      return (peer.peer->closest(p, -1).point - p).norm();
    });
    std::fprintf(stderr, "# %s%s max |error| vs brute force %.2g m (points beyond %.0e m)\n",
                 mesh_prefix.c_str(), peer.peer->name(), error, beyond);
    if (error > 1e-9) {
      std::fprintf(stderr, "# %s is not exact to 1e-9 m on this mesh\n", peer.peer->name());
      all_exact = false;
    }
  }
  ius::bench::report(mesh_prefix + "surface_query_peers_exact", all_exact ? 1.0 : 0.0, "bool");

  std::vector<MethodFigures> figures;
  MethodFigures ours{"surface_query", {}, {}, {}, {}, true};
  ours.path_cold = timeEach(path, overhead_ns, ours_cold);
  ours.random_cold = timeEach(random, overhead_ns, ours_cold);
  ours.path_warm = timeEach(path, overhead_ns, ours_warm);
  ours.random_warm = timeEach(random, overhead_ns, ours_warm);
  figures.push_back(ours);
  for (auto& peer : peers) {
    MethodFigures f{
        std::string(peer.peer->name()) + "_query", {}, {}, {}, {}, peer.peer->warmStartSupported()};
    const auto cold = [&](const Eigen::Vector3d& p) {
      ius::bench::doNotOptimize(peer.peer->closest(p, -1).point);
    };
    const auto warm = [&](const Eigen::Vector3d& p) {
      const auto answer = peer.peer->closest(p, peer.last);
      peer.last = answer.triangle;
      ius::bench::doNotOptimize(answer.point);
    };
    f.path_cold = timeEach(path, overhead_ns, cold);
    f.random_cold = timeEach(random, overhead_ns, cold);
    if (f.has_warm) {
      peer.last = -1;
      f.path_warm = timeEach(path, overhead_ns, warm);
      f.random_warm = timeEach(random, overhead_ns, warm);
    }
    figures.push_back(f);
  }
  for (const auto& f : figures) reportFigures(mesh_prefix, f);

  // Best peer: on the path the fastest of each peer's best mode (warm where it has one); on
  // random points the fastest cold (a jump gives no useful warm start to anyone).
  double best_path = 1e300, best_random = 1e300;
  for (std::size_t i = 1; i < figures.size(); ++i) {
    const auto& f = figures[i];
    best_path =
        std::min(best_path, f.has_warm ? std::min(f.path_warm.median_ns, f.path_cold.median_ns)
                                       : f.path_cold.median_ns);
    best_random = std::min(best_random, f.random_cold.median_ns);
  }
  ius::bench::report(mesh_prefix + "surface_query_vs_best_peer_speedup",
                     best_path / ours.path_warm.median_ns, "x");
  ius::bench::report(mesh_prefix + "surface_query_random_vs_best_peer_speedup",
                     best_random / ours.random_cold.median_ns, "x");
  ius::bench::report(mesh_prefix + "surface_query_random_p99_vs_median",
                     ours.random_cold.p99_ns / ours.random_cold.median_ns, "x");
}

// The real cortex shipped with the project (data/cortex; IUS_CORTEX_DATA_DIR is set on ius-bench).
std::filesystem::path sharedCortex() {
  return std::filesystem::path(IUS_CORTEX_DATA_DIR) / "cortex_hemisphere.ply";
}

}  // namespace

IUS_BENCH(surface_query_vs_peers) {
  (void)context;
  ius::geometry::BrainDomeParams params;
  params.rings = 129;  // 99,846 triangles
  const ius::geometry::BrainDome dome(params);
  ius::surface::SurfaceBuildParams build;
  build.chart.origin = Eigen::Vector3d(0, 0, params.height);
  build.chart.focus_radius = 0.05;
  benchOneMesh("", dome.mesh(), build);

  const std::filesystem::path cortex_file = sharedCortex();
  ius::geometry::TriangleMesh cortex;
  if (cortex_file.empty() || !std::filesystem::exists(cortex_file)) {
    std::fprintf(stderr, "# real cortex not found (%s): cortex_ figures skipped\n",
                 cortex_file.c_str());
    return;
  }
  if (const auto error = ius::geometry::readPly(cortex_file.string(), cortex)) {
    std::fprintf(stderr, "# %s: %s\n", cortex_file.c_str(), error->c_str());
    return;
  }
  // The chart's focus: the top of the hemisphere (its dorsal cap, the part a craniotomy exposes).
  Eigen::Vector3d top = cortex.vertices.front();
  for (const auto& v : cortex.vertices) {
    if (v.z() > top.z()) top = v;
  }
  // A closed surface: the scan region is the dorsal part facing up, 45 mm around the top.
  build.chart.origin = top;
  build.chart.focus_radius = 0.04;
  build.region_radius_m = 0.045;
  build.region_max_angle_deg = 80.0;
  build.region_facing = Eigen::Vector3d::UnitZ();
  benchOneMesh("cortex_", cortex, build);
}
