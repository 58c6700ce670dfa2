#include "harness/mesh_faults.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include <Eigen/Geometry>

#include "geometry/mesh_generators.hpp"
#include "ipc/mesh_channel_layout.hpp"

namespace ius::harness {

namespace {

Eigen::Vector3d centroid(const geometry::TriangleMesh& mesh) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) sum += v;
  return sum / static_cast<double>(std::max<std::size_t>(1, mesh.vertices.size()));
}

geometry::TriangleMesh scaledAbout(geometry::TriangleMesh mesh, double factor) {
  const Eigen::Vector3d c = centroid(mesh);
  for (auto& v : mesh.vertices) v = c + factor * (v - c);
  return mesh;
}

}  // namespace

// A welded, watertight sphere: a cube's six n x n grids sharing their edge vertices, projected
// onto the sphere.
geometry::TriangleMesh closedSphere(const Eigen::Vector3d& centre, double radius, int n) {
  geometry::TriangleMesh mesh;
  std::map<std::array<long, 3>, int> index;
  auto vertex = [&](const Eigen::Vector3d& p) {
    const std::array<long, 3> key{std::lround(p.x() * n * 2), std::lround(p.y() * n * 2),
                                  std::lround(p.z() * n * 2)};
    const auto [it, inserted] = index.emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(centre + radius * p.normalized());
    return it->second;
  };
  for (int axis = 0; axis < 3; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      const Eigen::Vector3d normal = side * Eigen::Vector3d::Unit(axis);
      const Eigen::Vector3d u = Eigen::Vector3d::Unit((axis + 1) % 3);
      const Eigen::Vector3d v = normal.cross(u);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) {
          auto at = [&](int a, int b) {
            return vertex(normal + (2.0 * a / n - 1.0) * u + (2.0 * b / n - 1.0) * v);
          };
          const int a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
          mesh.triangles.emplace_back(a, b, c);  // u x v = normal: counter-clockwise outside
          mesh.triangles.emplace_back(a, c, d);
        }
      }
    }
  }
  return mesh;
}

geometry::TriangleMesh faultyMesh(const geometry::TriangleMesh& dome, const std::string& kind,
                                  double raise_m) {
  geometry::TriangleMesh mesh = dome;
  if (kind == "dome") return mesh;
  if (kind == "nan") {
    mesh.vertices[mesh.vertices.size() / 2].z() = std::numeric_limits<double>::quiet_NaN();
  } else if (kind == "bad_index") {
    mesh.triangles[7][2] = static_cast<int>(mesh.vertices.size()) + 4096;
  } else if (kind == "flipped") {
    for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  } else if (kind == "wall") {
    // A flat patch standing 70 deg from the table: most of its area is a vertical wall.
    geometry::PlaneParams params;
    params.divisions_x = params.divisions_y = 8;
    mesh = geometry::makePlane(params);
    const Eigen::Matrix3d tilt =
        Eigen::AngleAxisd(70.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()).matrix();
    for (auto& v : mesh.vertices) v = Eigen::Vector3d(0.5, 0.0, 0.15) + tilt * v;
  } else if (kind == "tiny") {
    double extent = 0.0;
    Eigen::AlignedBox3d box;
    for (const auto& v : mesh.vertices) box.extend(v);
    extent = box.sizes().maxCoeff();
    mesh = scaledAbout(mesh, 1e-4 / extent);  // a 0.1 mm patch
  } else if (kind == "wrong_units") {
    mesh = scaledAbout(mesh, 1000.0);  // a brain in mm read as m
  } else if (kind == "soup") {
    geometry::TriangleMesh soup;
    for (const auto& t : mesh.triangles) {
      const int base = static_cast<int>(soup.vertices.size());
      for (int k = 0; k < 3; ++k) soup.vertices.push_back(mesh.vertices[t[k]]);
      soup.triangles.emplace_back(base, base + 1, base + 2);
    }
    mesh = soup;
  } else if (kind == "pieces") {
    const int n = static_cast<int>(mesh.vertices.size());
    const std::size_t triangles = mesh.triangles.size();
    for (int i = 0; i < n; ++i)
      mesh.vertices.push_back(mesh.vertices[i] + Eigen::Vector3d(0, 0.2, 0));
    for (std::size_t i = 0; i < triangles; ++i) {
      mesh.triangles.push_back(mesh.triangles[i] + Eigen::Vector3i::Constant(n));
    }
  } else if (kind == "closed") {
    mesh = closedSphere(Eigen::Vector3d(0.5, 0.0, 0.05), 0.05, 8);
  } else if (kind == "raised") {
    for (auto& v : mesh.vertices) v.z() += raise_m;  // plausible, but off the tissue
  } else if (kind == "moved_far") {
    for (auto& v : mesh.vertices) v += Eigen::Vector3d(2.0, 0.0, 0.0);
  } else {
    throw std::invalid_argument("mesh fault: unknown mesh '" + kind + "'");
  }
  return mesh;
}

void corruptPublishedSlot(ipc::MeshWriter& writer, const std::string& kind, bool on) {
  auto* header = static_cast<ipc::MeshChannelHeader*>(writer.rawRegion());
  ipc::MeshSlotHeader* slot =
      ipc::meshSlot(writer.rawRegion(), header->published_slot.load(), header->slot_bytes.load());
  if (kind == "wrong_size") {
    if (on) slot->vertex_count.store(writer.capacity().max_vertices + 1000);
  } else if (kind == "torn") {
    slot->sequence.fetch_add(1);  // odd: mid-write; the next call makes it even again
    (void)on;
  } else {
    throw std::invalid_argument("mesh fault: unknown slot corruption '" + kind + "'");
  }
}

}  // namespace ius::harness
