// Surface benches on the ~100k-triangle brain dome: ingest time, and the RT closest-point query
// against fcl::distance of a small sphere on the same BVHModel along the same path (a raster
// 5-20 mm above the surface plus contact-depth points), all in one run.
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "bench/bench_registry.hpp"
#include "control/surface/closest_point.hpp"
#include "geometry/brain_dome.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double elapsedNs(Clock::time_point start, Clock::time_point end) {
  return static_cast<double>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(end - start).count());
}

// A raster scan as the RT loop sees it: 10 mm/s sampled at 1 kHz (10 um per query), lines
// 100 mm long and 10 mm apart over the central footprint, alternating direction, at heights
// 20, 15, 10 and 5 mm above the surface (approach) and 0, -1, -2 mm (contact, pressed in).
std::vector<Eigen::Vector3d> scanPath(const ius::geometry::BrainDome& dome) {
  std::vector<Eigen::Vector3d> path;
  const double heights[] = {0.02, 0.015, 0.01, 0.005, 0.0, -0.001, -0.002};
  const int samples = 10000;
  for (int line = 0; line < 7; ++line) {
    const double y = -0.03 + 0.01 * line;
    for (int i = 0; i < samples; ++i) {
      const int j = line % 2 ? samples - 1 - i : i;
      const double x = -0.05 + 0.1 * j / (samples - 1);
      path.emplace_back(x, y, dome.height(x, y) + heights[line]);
    }
  }
  return path;
}

}  // namespace

IUS_BENCH(surface_query_vs_fcl) {
  (void)context;
  ius::geometry::BrainDomeParams params;
  params.rings = 129;  // 99,846 triangles
  const ius::geometry::BrainDome dome(params);
  ius::geometry::TriangleMesh mesh = dome.mesh();
  std::fprintf(stderr, "# dome: %zu triangles, %zu vertices\n", mesh.triangles.size(),
               mesh.vertices.size());

  ius::surface::SurfaceBuildParams build;
  build.chart.origin = Eigen::Vector3d(0, 0, params.height);
  build.chart.focus_radius = 0.05;
  std::vector<double> ingest_ms;
  std::shared_ptr<const ius::surface::SurfaceModel> model;
  for (int repeat = 0; repeat < 3; ++repeat) {
    const auto start = Clock::now();
    auto result = ius::surface::buildSurfaceModel(mesh, build);
    const auto end = Clock::now();
    if (!result.ok()) {
      std::fprintf(stderr, "surface bench: %s\n", result.error.c_str());
      return;
    }
    ingest_ms.push_back(elapsedNs(start, end) * 1e-6);
    model = result.model;
  }
  std::fprintf(stderr, "# ingest: normals+edges %.0f ms, chart %.0f ms, bvh %.0f ms\n",
               model->build_timings.normals_ms, model->build_timings.chart_ms,
               model->build_timings.bvh_ms);
  std::fprintf(stderr, "# ingest thread CPU: normals+chart %.0f ms, bvh %.0f ms (in parallel)\n",
               model->build_timings.chart_cpu_ms, model->build_timings.bvh_cpu_ms);
  std::fprintf(stderr, "# chart iterations %d, flipped %d, bvh depth %d\n", model->chart.iterations,
               model->chart.flipped_triangles, model->bvh_depth);
  ius::bench::report("surface_ingest_ms_100k", ius::bench::median(ingest_ms), "ms");

  const std::vector<Eigen::Vector3d> path = scanPath(dome);
  // Our query: consecutive points share the scratch (warm start), as in the RT loop. The clock
  // costs ~0.1 us on this VM, so each sample is a batch of kBatch consecutive queries / kBatch.
  constexpr int kBatch = 16;
  ius::surface::QueryScratch scratch;
  ius::surface::SurfacePoint out;
  std::vector<double> query_ns;
  long visited = 0, tested = 0, queries = 0;
  for (int pass = 0; pass < 2; ++pass) {
    for (std::size_t first = 0; first + kBatch <= path.size(); first += kBatch) {
      const auto start = Clock::now();
      for (int i = 0; i < kBatch; ++i) {
        ius::surface::closestPoint(*model, scratch, path[first + static_cast<std::size_t>(i)], out);
        ius::bench::doNotOptimize(out.signed_distance);
        visited += scratch.nodes_visited;
        tested += scratch.triangles_tested;
      }
      const auto end = Clock::now();
      query_ns.push_back(elapsedNs(start, end) / kBatch);
      queries += kBatch;
    }
  }
  std::fprintf(stderr, "# mean per query: BVH nodes visited %.1f, triangles tested %.1f\n",
               static_cast<double>(visited) / static_cast<double>(queries),
               static_cast<double>(tested) / static_cast<double>(queries));

  // FCL: distance of a 1 mm sphere against the same BVHModel, default request.
  const fcl::Sphered sphere(0.001);
  const fcl::Transform3d identity = fcl::Transform3d::Identity();
  std::vector<double> fcl_ns;
  fcl_ns.reserve(path.size());
  double max_disagreement = 0.0;
  for (std::size_t k = 0; k < path.size(); k += 10) {
    const Eigen::Vector3d& p = path[k];
    fcl::Transform3d at = fcl::Transform3d::Identity();
    at.translation() = p;
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    const auto start = Clock::now();
    fcl::distance(model->bvh.get(), identity, &sphere, at, request, result);
    const auto end = Clock::now();
    ius::bench::doNotOptimize(result.min_distance);
    fcl_ns.push_back(elapsedNs(start, end));
    ius::surface::closestPoint(*model, scratch, p, out);
    if (out.signed_distance > 0.002) {  // FCL reports separation distance only when apart
      max_disagreement =
          std::max(max_disagreement, std::abs(result.min_distance - (out.signed_distance - 0.001)));
    }
  }
  std::fprintf(stderr, "# max |fcl - ours| where separated: %.3g m\n", max_disagreement);
  const double ours = ius::bench::median(query_ns);
  const double theirs = ius::bench::median(fcl_ns);
  ius::bench::report("surface_query_ns_median", ours, "ns");
  ius::bench::report("fcl_distance_ns_median", theirs, "ns");
  ius::bench::report("surface_query_vs_fcl_speedup", theirs / ours, "x");
}
