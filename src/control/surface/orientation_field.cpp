#include "control/surface/orientation_field.hpp"

#include <algorithm>
#include <cmath>

namespace ius::surface {

namespace {

// The grid stays small whatever the mesh: cells of sigma / 2, at most this many per side.
constexpr int kMaxCellsPerSide = 1024;

struct Grid {
  int nx = 0, ny = 0;
  double cell = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector3d> values;
  Eigen::Vector3d& at(int x, int y) { return values[static_cast<std::size_t>(y * nx + x)]; }
};

// Bilinear cell coordinates of s: the lower-left cell and the fractions inside it.
void locate(const Grid& grid, const Eigen::Vector2d& s, int& x, int& y, double& fx, double& fy) {
  const Eigen::Vector2d g = (s - grid.origin) / grid.cell;
  x = std::clamp(static_cast<int>(std::floor(g.x())), 0, grid.nx - 2);
  y = std::clamp(static_cast<int>(std::floor(g.y())), 0, grid.ny - 2);
  fx = std::clamp(g.x() - x, 0.0, 1.0);
  fy = std::clamp(g.y() - y, 0.0, 1.0);
}

void blurAxis(Grid& grid, const std::vector<double>& kernel, bool along_x) {
  const int radius = static_cast<int>(kernel.size()) - 1;
  const int length = along_x ? grid.nx : grid.ny;
  const int lines = along_x ? grid.ny : grid.nx;
  std::vector<Eigen::Vector3d> line(static_cast<std::size_t>(length));
  for (int l = 0; l < lines; ++l) {
    for (int i = 0; i < length; ++i)
      line[static_cast<std::size_t>(i)] = along_x ? grid.at(i, l) : grid.at(l, i);
    for (int i = 0; i < length; ++i) {
      Eigen::Vector3d sum = kernel[0] * line[static_cast<std::size_t>(i)];
      for (int k = 1; k <= radius; ++k) {
        if (i - k >= 0)
          sum += kernel[static_cast<std::size_t>(k)] * line[static_cast<std::size_t>(i - k)];
        if (i + k < length)
          sum += kernel[static_cast<std::size_t>(k)] * line[static_cast<std::size_t>(i + k)];
      }
      (along_x ? grid.at(i, l) : grid.at(l, i)) = sum;
    }
  }
}

}  // namespace

std::vector<Eigen::Vector3d> smoothOrientationNormals(const geometry::TriangleMesh& mesh,
                                                      const SurfaceChart& chart,
                                                      const std::vector<Eigen::Vector3d>& normals,
                                                      double sigma_m) {
  if (!(sigma_m > 0.0) || chart.s.size() != normals.size() || normals.empty()) return normals;
  const std::size_t n = normals.size();

  // Area per vertex (a third of each adjacent triangle): the normals' weights.
  std::vector<double> area(n, 0.0);
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const double third = (mesh.vertices[static_cast<std::size_t>(tri[1])] - a)
                             .cross(mesh.vertices[static_cast<std::size_t>(tri[2])] - a)
                             .norm() /
                         6.0;
    for (int k = 0; k < 3; ++k) area[static_cast<std::size_t>(tri[k])] += third;
  }

  Eigen::Vector2d low = chart.s[0], high = chart.s[0];
  for (const Eigen::Vector2d& s : chart.s) {
    low = low.cwiseMin(s);
    high = high.cwiseMax(s);
  }
  Grid grid;
  const double margin = 3.0 * sigma_m;
  const Eigen::Vector2d extent = high - low + Eigen::Vector2d::Constant(2.0 * margin);
  grid.cell = std::max(0.5 * sigma_m, extent.maxCoeff() / (kMaxCellsPerSide - 1));
  grid.origin = low - Eigen::Vector2d::Constant(margin);
  grid.nx = std::max(2, static_cast<int>(std::ceil(extent.x() / grid.cell)) + 1);
  grid.ny = std::max(2, static_cast<int>(std::ceil(extent.y() / grid.cell)) + 1);
  grid.values.assign(static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny),
                     Eigen::Vector3d::Zero());

  for (std::size_t v = 0; v < n; ++v) {
    int x = 0, y = 0;
    double fx = 0.0, fy = 0.0;
    locate(grid, chart.s[v], x, y, fx, fy);
    const Eigen::Vector3d weighted = area[v] * normals[v];
    grid.at(x, y) += (1.0 - fx) * (1.0 - fy) * weighted;
    grid.at(x + 1, y) += fx * (1.0 - fy) * weighted;
    grid.at(x, y + 1) += (1.0 - fx) * fy * weighted;
    grid.at(x + 1, y + 1) += fx * fy * weighted;
  }

  const int radius = static_cast<int>(std::ceil(3.0 * sigma_m / grid.cell));
  std::vector<double> kernel(static_cast<std::size_t>(radius) + 1);
  for (int k = 0; k <= radius; ++k) {
    const double r = k * grid.cell / sigma_m;
    kernel[static_cast<std::size_t>(k)] = std::exp(-0.5 * r * r);
  }
  blurAxis(grid, kernel, true);
  blurAxis(grid, kernel, false);

  std::vector<Eigen::Vector3d> smoothed(n);
  for (std::size_t v = 0; v < n; ++v) {
    int x = 0, y = 0;
    double fx = 0.0, fy = 0.0;
    locate(grid, chart.s[v], x, y, fx, fy);
    const Eigen::Vector3d sum =
        (1.0 - fx) * (1.0 - fy) * grid.at(x, y) + fx * (1.0 - fy) * grid.at(x + 1, y) +
        (1.0 - fx) * fy * grid.at(x, y + 1) + fx * fy * grid.at(x + 1, y + 1);
    // Where the chart folds distant parts together the average may turn away: keep the vertex's
    // own normal there rather than a direction the surface does not have.
    smoothed[v] = sum.norm() > 1e-15 && sum.dot(normals[v]) > 0.5 * sum.norm()
                      ? Eigen::Vector3d(sum.normalized())
                      : normals[v];
  }
  return smoothed;
}

}  // namespace ius::surface
