// Issue 14 item 5: STL (binary and ASCII) and OBJ beside PLY. Each reader is checked against an
// independent writer (the hand-written text or bytes of the format) and by round trips of the
// dome through the project's writers; an STL is a triangle soup until welded (item 3).
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <catch2/catch.hpp>

#include "geometry/brain_dome.hpp"
#include "geometry/mesh_io.hpp"
#include "geometry/mesh_weld.hpp"
#include "geometry/ply_io.hpp"
#include "mesh_test_helpers.hpp"

using namespace ius::geometry;

namespace {

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("ius_mesh_io_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
}

TriangleMesh dome() {
  BrainDomeParams params;
  params.rings = 12;
  return BrainDome(params).mesh();
}

}  // namespace

TEST_CASE("mesh io: a hand-written ASCII STL tetrahedron is read as a soup", "[geometry][io]") {
  const std::string path = tempPath("tetra.stl");
  writeText(path,
            "solid tetra\n"
            " facet normal 0 0 -1\n  outer loop\n   vertex 0 0 0\n   vertex 0 1 0\n"
            "   vertex 1 0 0\n  endloop\n endfacet\n"
            " facet normal 0 -1 0\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
            "   vertex 0 0 1\n  endloop\n endfacet\n"
            " facet normal -1 0 0\n  outer loop\n   vertex 0 0 0\n   vertex 0 0 1\n"
            "   vertex 0 1 0\n  endloop\n endfacet\n"
            " facet normal 1 1 1\n  outer loop\n   vertex 1 0 0\n   vertex 0 1 0\n"
            "   vertex 0 0 1\n  endloop\n endfacet\n"
            "endsolid tetra\n");
  TriangleMesh mesh;
  REQUIRE(readStl(path, mesh) == std::nullopt);
  CHECK(mesh.triangles.size() == 4);
  CHECK(mesh.vertices.size() == 12);  // every triangle its own corners
  CHECK(mesh.vertices[1] == Eigen::Vector3d(0, 1, 0));
  const WeldReport weld = weldVertices(mesh, 1e-9);
  CHECK(weld.merged_vertices == 8);
  CHECK(mesh.vertices.size() == 4);
  CHECK(test::boundaryEdgeCount(mesh) == 0);  // a closed tetrahedron once welded
  std::filesystem::remove(path);
}

TEST_CASE("mesh io: a binary STL whose header starts with solid is read as binary",
          "[geometry][io]") {
  const std::string path = tempPath("one.stl");
  {
    std::ofstream file(path, std::ios::binary);
    char header[80] = "solid but binary";
    file.write(header, 80);
    const std::uint32_t count = 1;
    file.write(reinterpret_cast<const char*>(&count), 4);
    const float record[12] = {0, 0, 1, 0, 0, 0, 0.01f, 0, 0, 0, 0.02f, 0};
    file.write(reinterpret_cast<const char*>(record), sizeof(record));
    const std::uint16_t attributes = 0;
    file.write(reinterpret_cast<const char*>(&attributes), 2);
  }
  TriangleMesh mesh;
  REQUIRE(readMesh(path, mesh) == std::nullopt);
  REQUIRE(mesh.triangles.size() == 1);
  CHECK(mesh.vertices[1].x() == Approx(0.01));
  CHECK(mesh.vertices[2].y() == Approx(0.02));
  std::filesystem::remove(path);
}

TEST_CASE("mesh io: the dome through binary and ASCII STL comes back after the weld",
          "[geometry][io]") {
  const TriangleMesh original = dome();
  for (const StlFormat format : {StlFormat::kBinary, StlFormat::kAscii}) {
    const std::string path = tempPath(format == StlFormat::kBinary ? "dome_b.stl" : "dome_a.stl");
    REQUIRE(writeStl(original, path, format) == std::nullopt);
    TriangleMesh soup;
    REQUIRE(readMesh(path, soup) == std::nullopt);
    REQUIRE(soup.triangles.size() == original.triangles.size());
    CHECK(soup.vertices.size() == 3 * original.triangles.size());
    CHECK(test::boundaryEdgeCount(soup) == static_cast<int>(3 * soup.triangles.size()));
    weldVertices(soup, 1e-6);  // float coordinates: 1e-8 m rounding
    CHECK(soup.vertices.size() == original.vertices.size());
    CHECK(test::boundaryEdgeCount(soup) == test::boundaryEdgeCount(original));
    for (std::size_t t = 0; t < original.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d a =
            original.vertices[static_cast<std::size_t>(original.triangles[t][k])];
        const Eigen::Vector3d b = soup.vertices[static_cast<std::size_t>(soup.triangles[t][k])];
        REQUIRE((a - b).norm() < 1e-7);
      }
    }
    std::filesystem::remove(path);
  }
}

TEST_CASE("mesh io: OBJ with slashes, negative indices and a quad", "[geometry][io]") {
  const std::string path = tempPath("quad.obj");
  writeText(path,
            "# a unit square as one quad, and a triangle with negative indices\n"
            "mtllib none.mtl\nv 0 0 0\nv 0.1 0 0\nv 0.1 0.1 0\nv 0 0.1 0\nvn 0 0 1\n"
            "vt 0 0\nf 1/1/1 2/1/1 3/1/1 4/1/1\nv 0.2 0 0\nf -4 -1 -3\n");
  TriangleMesh mesh;
  REQUIRE(readMesh(path, mesh) == std::nullopt);
  REQUIRE(mesh.vertices.size() == 5);
  REQUIRE(mesh.triangles.size() == 3);
  CHECK(mesh.triangles[0] == Eigen::Vector3i(0, 1, 2));
  CHECK(mesh.triangles[1] == Eigen::Vector3i(0, 2, 3));
  CHECK(mesh.triangles[2] == Eigen::Vector3i(1, 4, 2));
  // The project's writer and reader agree exactly (17 digits).
  const TriangleMesh original = dome();
  REQUIRE(writeObj(original, path) == std::nullopt);
  TriangleMesh back;
  REQUIRE(readObj(path, back) == std::nullopt);
  CHECK(back.vertices == original.vertices);
  CHECK(back.triangles == original.triangles);
  std::filesystem::remove(path);
}

TEST_CASE("mesh io: bad files are named with the line and the value", "[geometry][io]") {
  TriangleMesh mesh;
  const std::string obj = tempPath("bad.obj");
  writeText(obj, "v 0 0 0\nv 1 0 0\nf 1 2 7\n");
  auto error = readObj(obj, mesh);
  REQUIRE(error);
  CHECK_THAT(*error, Catch::Contains("line 3") && Catch::Contains("face index 7"));
  const std::string stl = tempPath("bad.stl");
  writeText(stl, "solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0\n");
  error = readStl(stl, mesh);
  REQUIRE(error);
  CHECK_THAT(*error, Catch::Contains("line 4"));
  writeText(stl,
            "not a mesh at all, and not 84 + 50 n bytes long either..........................");
  error = readStl(stl, mesh);
  REQUIRE(error);
  CHECK_THAT(*error, Catch::Contains("STL"));
  error = readMesh(tempPath("mesh.off"), mesh);
  REQUIRE(error);
  CHECK_THAT(*error, Catch::Contains("'off'"));
  CHECK(mesh.vertices.empty());  // unchanged on failure
  std::filesystem::remove(obj);
  std::filesystem::remove(stl);
}
