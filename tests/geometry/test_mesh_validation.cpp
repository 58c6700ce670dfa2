#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "geometry/mesh_generators.hpp"
#include "geometry/triangle_mesh.hpp"

using ius::geometry::MeshLimits;
using ius::geometry::TriangleMesh;
using ius::geometry::validateMesh;

namespace {
TriangleMesh twoTriangles() {
  TriangleMesh mesh;
  mesh.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  return mesh;
}
}  // namespace

TEST_CASE("a valid mesh passes validation") {
  CHECK_FALSE(validateMesh(twoTriangles()).has_value());
  CHECK_FALSE(validateMesh(ius::geometry::makePlane()).has_value());
}

TEST_CASE("empty meshes are rejected naming the empty field") {
  TriangleMesh mesh;
  CHECK(validateMesh(mesh).value() == "vertices is empty");
  mesh.vertices = {{0, 0, 0}};
  CHECK(validateMesh(mesh).value() == "triangles is empty");
}

TEST_CASE("non-finite vertices are rejected naming the vertex and axis") {
  TriangleMesh mesh = twoTriangles();
  mesh.vertices[2].y() = std::numeric_limits<double>::quiet_NaN();
  CHECK(validateMesh(mesh).value() == "vertices[2].y is nan");
  mesh = twoTriangles();
  mesh.vertices[3].z() = -std::numeric_limits<double>::infinity();
  CHECK(validateMesh(mesh).value() == "vertices[3].z is -inf");
}

TEST_CASE("indices out of range are rejected naming triangle, slot and value") {
  TriangleMesh mesh = twoTriangles();
  mesh.triangles[1][2] = 4;
  CHECK(validateMesh(mesh).value() == "triangles[1][2] = 4 is out of range [0, 4)");
  mesh.triangles[1][2] = -1;
  CHECK(validateMesh(mesh).value() == "triangles[1][2] = -1 is out of range [0, 4)");
}

TEST_CASE("degenerate triangles are rejected") {
  TriangleMesh mesh = twoTriangles();
  mesh.triangles[0] = {1, 1, 2};
  CHECK(validateMesh(mesh).value().find("triangles[0] = (1, 1, 2) is degenerate") == 0);
  mesh = twoTriangles();
  mesh.vertices[2] = {2, 0, 0};  // collinear with vertices 0 and 1
  const auto error = validateMesh(mesh);
  REQUIRE(error.has_value());
  CHECK(error->find("triangles[0] is degenerate: area 0") == 0);
}

TEST_CASE("meshes over capacity are rejected") {
  MeshLimits limits;
  limits.max_triangles = 1;
  CHECK(validateMesh(twoTriangles(), limits).value() == "triangles has 2 entries, over capacity 1");
  limits = MeshLimits{};
  limits.max_vertices = 3;
  CHECK(validateMesh(twoTriangles(), limits).value() == "vertices has 4 entries, over capacity 3");
}

TEST_CASE("coordinates far outside any workspace are rejected (unit mix-up)") {
  TriangleMesh mesh = twoTriangles();
  mesh.vertices[1].x() = 350.0;  // millimetres given as metres
  const auto error = validateMesh(mesh);
  REQUIRE(error.has_value());
  CHECK(error->find("vertices[1].x = 350 exceeds max_abs_coordinate") == 0);
}

TEST_CASE("surface area of a unit square is 1") {
  CHECK(ius::geometry::surfaceArea(twoTriangles()) == Approx(1.0));
}
