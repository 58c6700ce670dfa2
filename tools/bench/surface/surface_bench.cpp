// Surface ingest on the ~100k-triangle brain dome (median of 3 builds), with where the time went.
// The closest-point query against its peers is bench/peers/surface_query_peers_bench.cpp.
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

}  // namespace

IUS_BENCH(surface_ingest) {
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
}
