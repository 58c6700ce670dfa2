#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/math/bv/OBBRSS.h>
#include <catch2/catch.hpp>
#include <map>

#include "control/surface/closest_point.hpp"
#include "control/surface/surface_model.hpp"
#include "geometry/mesh_generators.hpp"

using namespace ius;

TEST_CASE("surface model: normals, edges, BVH of a sphere cap") {
  geometry::SphereCapParams cap;
  cap.radius = 0.1;
  cap.cap_angle = 0.8;
  cap.rings = 12;
  const auto mesh = geometry::makeSphereCap(cap);
  const auto result = surface::buildSurfaceModel(mesh);
  INFO(result.error);
  REQUIRE(result.ok());
  const auto& model = *result.model;
  const std::size_t m = mesh.triangles.size();
  // Interior vertex normals approximate the radial direction; all normals are unit.
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    REQUIRE(model.vertex_normals[i].norm() == Approx(1.0));
    const double polar = std::acos(mesh.vertices[i].z() / 0.1);
    if (polar < 0.75) REQUIRE(model.vertex_normals[i].dot(mesh.vertices[i] / 0.1) > 0.9999);
  }
  // Edges: each index names the same undirected vertex pair from every triangle using it.
  std::map<int, std::pair<int, int>> pair_of;
  std::map<int, int> uses;
  for (std::size_t t = 0; t < m; ++t) {
    REQUIRE(model.face_normals[t].norm() == Approx(1.0));
    for (int k = 0; k < 3; ++k) {
      const int edge = model.triangle_edges[t][k];
      REQUIRE(edge >= 0);
      const int a = mesh.triangles[t][k], b = mesh.triangles[t][(k + 1) % 3];
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      if (pair_of.count(edge)) REQUIRE(pair_of[edge] == key);
      pair_of[edge] = key;
      ++uses[edge];
      // The pseudo-normal of an edge is the normalised sum of its faces' normals.
      REQUIRE(model.edge_normals[static_cast<std::size_t>(edge)].dot(model.face_normals[t]) > 0.9);
    }
  }
  CHECK(pair_of.size() == model.edge_normals.size());
  int boundary = 0;
  for (const auto& [edge, n] : uses) boundary += (n == 1);
  CHECK(boundary == 6 * 12);
  // FCL tree: a full binary tree with one triangle per leaf.
  CHECK(model.bvh->getNumBVs() == static_cast<int>(2 * m - 1));
  CHECK(model.bvh_depth > 0);
  CHECK(model.bvh_depth + 2 <= surface::QueryScratch::kStackCapacity);
  CHECK(model.mean_edge_length > 0.0);
}

TEST_CASE("surface model: invalid meshes are rejected naming the field") {
  auto mesh = geometry::makePlane();
  mesh.triangles[5][1] = 99999;
  auto result = surface::buildSurfaceModel(mesh);
  CHECK_FALSE(result.ok());
  CHECK(result.model == nullptr);
  CHECK(result.error.find("mesh: triangles[5][1] = 99999 is out of range") == 0);
  // A vertex no triangle uses has no normal.
  mesh = geometry::makePlane();
  mesh.vertices.emplace_back(1, 1, 1);
  result = surface::buildSurfaceModel(mesh);
  CHECK_FALSE(result.ok());
  CHECK(result.error.find("is used by no triangle") != std::string::npos);
}

TEST_CASE("surface model ids are unique") {
  const auto a = surface::buildSurfaceModel(geometry::makePlane());
  const auto b = surface::buildSurfaceModel(geometry::makePlane());
  REQUIRE(a.ok());
  REQUIRE(b.ok());
  CHECK(a.model->id != b.model->id);
}
