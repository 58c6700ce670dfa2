#include "sim/procedure/coarse_scan.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "control/surface/board_build_params.hpp"

namespace ius::procedure {

RigOptions cortexCapRigOptions(std::shared_ptr<const geometry::TriangleMesh> cap) {
  RigOptions options;
  if (!cap || cap->vertices.empty()) throw std::invalid_argument("cortexCapRigOptions: no mesh");
  options.phantom = Phantom::kMesh;
  options.adjust_board = [](board::Board& board) {
    board.scan.chart_s1_direction = Eigen::Vector3d::UnitY();
    board.scan.envelope_bridge_radius_m = 0.006;  // the real cortex: scan its envelope
    board.scan.orientation_smoothing_m = 0.012;   // the face's width: gyri are ~10 mm apart
  };
  // The start: a level crown near the top (as BrainDome::levelCrown), where the controller's
  // orientation field (the board's preparation) is closest to vertical, so that the probe coming
  // from above starts aligned, as after a procedure's approach.
  Eigen::Vector3d top = cap->vertices.front();
  for (const Eigen::Vector3d& v : cap->vertices) {
    if (v.z() > top.z()) top = v;
  }
  // The field on the board the rig runs on (its face-averaged field) with the changes.
  const board::Board board = rigBoard(options);
  const surface::SurfaceBuildResult field =
      surface::buildSurfaceModel(*cap, surface::buildParamsFromBoard(board, top));
  if (field.ok()) {
    const surface::SurfaceModel& model = *field.model;
    double best = -1.0;
    for (std::size_t v = 0; v < model.mesh.vertices.size(); ++v) {
      const Eigen::Vector3d& p = model.mesh.vertices[v];
      if ((p - top).head<2>().norm() > 0.015 || p.z() < top.z() - 0.004) continue;
      if (model.orientation_normals[v].z() > best) {
        best = model.orientation_normals[v].z();
        options.phantom_start = p;
      }
    }
  }
  options.phantom_mesh = std::move(cap);
  return options;
}

geometry::TriangleMesh heightFieldScan(const geometry::TriangleMesh& mesh, double spacing_m) {
  if (!(spacing_m > 0.0) || mesh.vertices.empty()) {
    throw std::invalid_argument("heightFieldScan: spacing_m must be > 0 and the mesh not empty");
  }
  Eigen::Vector2d low = mesh.vertices[0].head<2>(), high = low;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    low = low.cwiseMin(v.head<2>());
    high = high.cwiseMax(v.head<2>());
  }
  const int nx = static_cast<int>(std::floor((high.x() - low.x()) / spacing_m)) + 1;
  const int ny = static_cast<int>(std::floor((high.y() - low.y()) / spacing_m)) + 1;
  constexpr double kMiss = -std::numeric_limits<double>::infinity();
  std::vector<double> height(static_cast<std::size_t>(nx * ny), kMiss);
  // Scatter each triangle's covered grid points (the highest hit wins).
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& c = mesh.vertices[static_cast<std::size_t>(tri[2])];
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-18) continue;  // vertical in xy: no ray hits it inside
    const double x0 = std::min({a.x(), b.x(), c.x()}), x1 = std::max({a.x(), b.x(), c.x()});
    const double y0 = std::min({a.y(), b.y(), c.y()}), y1 = std::max({a.y(), b.y(), c.y()});
    for (int i = static_cast<int>(std::ceil((x0 - low.x()) / spacing_m));
         i <= static_cast<int>(std::floor((x1 - low.x()) / spacing_m)); ++i) {
      for (int j = static_cast<int>(std::ceil((y0 - low.y()) / spacing_m));
           j <= static_cast<int>(std::floor((y1 - low.y()) / spacing_m)); ++j) {
        if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
        const double x = low.x() + i * spacing_m, y = low.y() + j * spacing_m;
        const double l1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
        const double l2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
        if (l1 < 0.0 || l2 < 0.0 || l1 + l2 > 1.0) continue;
        const double z = a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z());
        double& h = height[static_cast<std::size_t>(j * nx + i)];
        if (z > h) h = z;
      }
    }
  }
  geometry::TriangleMesh out;
  std::vector<int> index(height.size(), -1);
  auto vertexAt = [&](int i, int j) {
    int& k = index[static_cast<std::size_t>(j * nx + i)];
    if (k < 0) {
      k = static_cast<int>(out.vertices.size());
      out.vertices.emplace_back(low.x() + i * spacing_m, low.y() + j * spacing_m,
                                height[static_cast<std::size_t>(j * nx + i)]);
    }
    return k;
  };
  auto hit = [&](int i, int j) { return height[static_cast<std::size_t>(j * nx + i)] > kMiss; };
  for (int j = 0; j + 1 < ny; ++j) {
    for (int i = 0; i + 1 < nx; ++i) {
      if (!(hit(i, j) && hit(i + 1, j) && hit(i, j + 1) && hit(i + 1, j + 1))) continue;
      const int v00 = vertexAt(i, j), v10 = vertexAt(i + 1, j);
      const int v01 = vertexAt(i, j + 1), v11 = vertexAt(i + 1, j + 1);
      out.triangles.emplace_back(v00, v10, v11);  // counter-clockwise seen from +z
      out.triangles.emplace_back(v00, v11, v01);
    }
  }
  return out;
}

}  // namespace ius::procedure
