#include <catch2/catch.hpp>
#include <cmath>

#include "geometry/brain_dome.hpp"
#include "geometry/mesh_generators.hpp"
#include "geometry/mesh_perturbation.hpp"
#include "mesh_test_helpers.hpp"

using namespace ius::geometry;

TEST_CASE("addNoise has the requested standard deviation and is seeded") {
  PlaneParams params;
  params.divisions_x = params.divisions_y = 100;
  const TriangleMesh mesh = makePlane(params);
  const double sigma = 0.0005;
  const TriangleMesh noisy = addNoise(mesh, sigma, 7);
  REQUIRE(noisy.triangles == mesh.triangles);
  double sum = 0.0, sum_sq = 0.0;
  const std::size_t n = 3 * mesh.vertices.size();
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d delta = noisy.vertices[i] - mesh.vertices[i];
    sum += delta.sum();
    sum_sq += delta.squaredNorm();
  }
  const double mean = sum / static_cast<double>(n);
  const double stddev = std::sqrt(sum_sq / static_cast<double>(n) - mean * mean);
  CHECK(std::abs(mean) < 0.05 * sigma);
  CHECK(stddev == Approx(sigma).epsilon(0.03));
  const TriangleMesh again = addNoise(mesh, sigma, 7);
  const TriangleMesh other = addNoise(mesh, sigma, 8);
  CHECK(again.vertices == noisy.vertices);
  CHECK(other.vertices != noisy.vertices);
}

TEST_CASE("punchHoles removes the triangles near the centres and compacts the vertices") {
  BrainDomeParams params;
  params.rings = 20;
  const TriangleMesh mesh = makeBrainDome(params);
  HoleParams holes;
  holes.count = 3;
  holes.radius = 0.008;
  holes.seed = 3;
  const TriangleMesh holed = punchHoles(mesh, holes);
  REQUIRE_FALSE(validateMesh(holed).has_value());
  CHECK(holed.triangles.size() < mesh.triangles.size());
  CHECK(holed.vertices.size() < mesh.vertices.size());
  // Every kept vertex is used by some triangle.
  std::vector<int> used(holed.vertices.size(), 0);
  for (const auto& t : holed.triangles) {
    for (int k = 0; k < 3; ++k) used[static_cast<std::size_t>(t[k])] = 1;
  }
  for (int u : used) REQUIRE(u == 1);
  // New boundary: the holes add boundary edges to the single rim loop.
  CHECK(ius::geometry::test::boundaryEdgeCount(holed) >
        ius::geometry::test::boundaryEdgeCount(mesh));
  // Explicit centres: nothing of the kept mesh has its centroid inside the hole.
  const Eigen::Vector3d centre = mesh.vertices[0];  // the dome's top vertex
  const TriangleMesh one = punchHoles(mesh, std::vector<Eigen::Vector3d>{centre}, 0.01);
  for (const auto& t : one.triangles) {
    const Eigen::Vector3d centroid = (one.vertices[static_cast<std::size_t>(t[0])] +
                                      one.vertices[static_cast<std::size_t>(t[1])] +
                                      one.vertices[static_cast<std::size_t>(t[2])]) /
                                     3.0;
    REQUIRE((centroid - centre).norm() >= 0.01);
  }
  CHECK(punchHoles(mesh, holes).vertices == holed.vertices);  // deterministic
}
