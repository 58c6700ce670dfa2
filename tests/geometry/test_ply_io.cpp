#include <catch2/catch.hpp>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "geometry/brain_dome.hpp"
#include "geometry/ply_io.hpp"

using namespace ius::geometry;

namespace {
std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("ius_test_" + name)).string();
}

void requireSameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  REQUIRE(a.vertices.size() == b.vertices.size());
  REQUIRE(a.triangles.size() == b.triangles.size());
  for (std::size_t i = 0; i < a.vertices.size(); ++i) REQUIRE(a.vertices[i] == b.vertices[i]);
  for (std::size_t i = 0; i < a.triangles.size(); ++i) REQUIRE(a.triangles[i] == b.triangles[i]);
}
}  // namespace

TEST_CASE("PLY round trip is bit-exact in binary and ASCII") {
  BrainDomeParams params;
  params.rings = 8;
  const TriangleMesh mesh = makeBrainDome(params);
  for (const PlyFormat format : {PlyFormat::kBinaryLittleEndian, PlyFormat::kAscii}) {
    const std::string path = tempPath("roundtrip.ply");
    REQUIRE_FALSE(writePly(mesh, path, format).has_value());
    TriangleMesh read;
    const auto error = readPly(path, read);
    INFO((error ? *error : std::string("ok")));
    REQUIRE_FALSE(error.has_value());
    requireSameMesh(mesh, read);
    std::remove(path.c_str());
  }
}

TEST_CASE("PLY reader accepts float vertices, extra properties, quads and other elements") {
  const std::string path = tempPath("foreign.ply");
  {
    std::ofstream out(path);
    out << "ply\nformat ascii 1.0\ncomment from another tool\n"
        << "element vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
        << "property uchar red\n"
        << "element face 1\nproperty list uchar uint vertex_index\nproperty float quality\n"
        << "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
        << "end_header\n"
        << "0 0 0 255\n1 0 0 255\n1 1 0 255\n0 1 0 255\n"
        << "4 0 1 2 3 0.5\n"
        << "0 1\n";
  }
  TriangleMesh mesh;
  const auto error = readPly(path, mesh);
  INFO((error ? *error : std::string("ok")));
  REQUIRE_FALSE(error.has_value());
  CHECK(mesh.vertices.size() == 4);
  REQUIRE(mesh.triangles.size() == 2);
  CHECK(mesh.triangles[0] == Eigen::Vector3i(0, 1, 2));
  CHECK(mesh.triangles[1] == Eigen::Vector3i(0, 2, 3));
  CHECK(mesh.vertices[2] == Eigen::Vector3d(1, 1, 0));
  std::remove(path.c_str());
}

TEST_CASE("PLY reader rejects bad files with a clear message and leaves the mesh unchanged") {
  const std::string path = tempPath("bad.ply");
  TriangleMesh mesh;
  mesh.vertices = {{7, 7, 7}};
  SECTION("missing file") {
    const auto error = readPly(tempPath("does_not_exist.ply"), mesh);
    REQUIRE(error.has_value());
    CHECK(error->find("cannot open") != std::string::npos);
  }
  SECTION("big endian") {
    std::ofstream(path) << "ply\nformat binary_big_endian 1.0\nend_header\n";
    const auto error = readPly(path, mesh);
    REQUIRE(error.has_value());
    CHECK(error->find("format 'binary_big_endian' is not supported") != std::string::npos);
  }
  SECTION("index out of range") {
    std::ofstream(path) << "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\n"
                        << "property double y\nproperty double z\nelement face 1\n"
                        << "property list uchar int vertex_indices\nend_header\n"
                        << "0 0 0\n1 0 0\n0 1 0\n3 0 1 9\n";
    const auto error = readPly(path, mesh);
    REQUIRE(error.has_value());
    CHECK(error->find("triangles[0][2] = 9 is out of range [0, 3)") != std::string::npos);
  }
  SECTION("truncated binary data") {
    std::ofstream(path, std::ios::binary)
        << "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty double x\n"
        << "property double y\nproperty double z\nend_header\n"
        << "short";
    const auto error = readPly(path, mesh);
    REQUIRE(error.has_value());
    CHECK(error->find("element vertex[0].x: unexpected end of data") != std::string::npos);
  }
  CHECK(mesh.vertices.size() == 1);
  CHECK(mesh.vertices[0] == Eigen::Vector3d(7, 7, 7));
  std::remove(path.c_str());
}
