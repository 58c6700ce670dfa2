#include "control/surface/envelope_surface.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace ius::surface {

namespace {

constexpr double kNone = -std::numeric_limits<double>::infinity();
constexpr std::size_t kMaxCells = 16'000'000;

struct Grid {
  int nx = 0, ny = 0;
  std::vector<double> h;
  double& at(int i, int j) { return h[static_cast<std::size_t>(j) * nx + i]; }
  double at(int i, int j) const { return h[static_cast<std::size_t>(j) * nx + i]; }
};

// Flat-disc dilation (max) or erosion (min) over the cells that have a value.
Grid morph(const Grid& in, const std::vector<std::pair<int, int>>& disc, bool dilate) {
  Grid out = in;
  for (int j = 0; j < in.ny; ++j) {
    for (int i = 0; i < in.nx; ++i) {
      if (!dilate && in.at(i, j) == kNone) continue;
      double best = dilate ? kNone : std::numeric_limits<double>::infinity();
      for (const auto& [di, dj] : disc) {
        const int a = i + di, b = j + dj;
        if (a < 0 || b < 0 || a >= in.nx || b >= in.ny) continue;
        const double v = in.at(a, b);
        if (v == kNone) continue;
        best = dilate ? std::max(best, v) : std::min(best, v);
      }
      out.at(i, j) = std::isfinite(best) ? best : kNone;
    }
  }
  return out;
}

// Coverage closing: cells within r of a covered cell, minus those within r of the uncovered rest.
std::vector<char> closeMask(const std::vector<char>& mask, int nx, int ny,
                            const std::vector<std::pair<int, int>>& disc) {
  auto apply = [&](const std::vector<char>& in, bool dilate) {
    std::vector<char> out(in.size(), 0);
    for (int j = 0; j < ny; ++j) {
      for (int i = 0; i < nx; ++i) {
        bool value = !dilate;
        for (const auto& [di, dj] : disc) {
          const int a = i + di, b = j + dj;
          const bool inside = a >= 0 && b >= 0 && a < nx && b < ny;
          const bool set = inside && in[static_cast<std::size_t>(b) * nx + a];
          if (dilate && set) {
            value = true;
            break;
          }
          if (!dilate && !set) {
            value = false;
            break;
          }
        }
        out[static_cast<std::size_t>(j) * nx + i] = value;
      }
    }
    return out;
  };
  return apply(apply(mask, true), false);
}

}  // namespace

std::optional<std::string> buildEnvelope(const geometry::TriangleMesh& region,
                                         const Eigen::Vector3d& facing,
                                         const Eigen::Vector3d& s1_direction,
                                         const EnvelopeParams& params,
                                         geometry::TriangleMesh& envelope) {
  if (!(params.spacing_m > 0.0)) return std::string("envelope: spacing_m must be > 0");
  if (!(params.bridge_radius_m >= 0.0))
    return std::string("envelope: bridge_radius_m must be >= 0");
  if (!(params.smoothing_m >= 0.0)) return std::string("envelope: smoothing_m must be >= 0");
  if (!(facing.allFinite() && facing.norm() > 1e-12)) {
    return std::string("envelope: facing is not a direction");
  }
  const Eigen::Vector3d w = facing.normalized();
  Eigen::Vector3d u = s1_direction - w * w.dot(s1_direction);
  if (!(u.allFinite() && u.norm() > 1e-9)) {
    return std::string("envelope: s1_direction is parallel to the facing direction");
  }
  u.normalize();
  const Eigen::Vector3d v = w.cross(u);
  if (region.vertices.empty()) return std::string("envelope: the region is empty");

  // Plane coordinates of the vertices and the grid over them.
  std::vector<Eigen::Vector3d> local(region.vertices.size());
  Eigen::Vector2d low(std::numeric_limits<double>::infinity(),
                      std::numeric_limits<double>::infinity());
  Eigen::Vector2d high = -low;
  for (std::size_t k = 0; k < region.vertices.size(); ++k) {
    const Eigen::Vector3d& p = region.vertices[k];
    local[k] = Eigen::Vector3d(p.dot(u), p.dot(v), p.dot(w));
    low = low.cwiseMin(local[k].head<2>());
    high = high.cwiseMax(local[k].head<2>());
  }
  const double h = params.spacing_m;
  Grid grid;
  grid.nx = static_cast<int>(std::floor((high.x() - low.x()) / h)) + 2;
  grid.ny = static_cast<int>(std::floor((high.y() - low.y()) / h)) + 2;
  if (static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny) > kMaxCells) {
    return "envelope: " + std::to_string(grid.nx) + " x " + std::to_string(grid.ny) +
           " cells at spacing_m " + std::to_string(h) + " exceed " + std::to_string(kMaxCells);
  }
  grid.h.assign(static_cast<std::size_t>(grid.nx) * grid.ny, kNone);

  // Z-buffer: the highest hit along w at each grid node.
  for (const Eigen::Vector3i& tri : region.triangles) {
    const Eigen::Vector3d& a = local[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d& b = local[static_cast<std::size_t>(tri[1])];
    const Eigen::Vector3d& c = local[static_cast<std::size_t>(tri[2])];
    const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
    if (std::abs(det) < 1e-18) continue;
    const int i0 =
        std::max(0, static_cast<int>(std::ceil((std::min({a.x(), b.x(), c.x()}) - low.x()) / h)));
    const int i1 = std::min(
        grid.nx - 1, static_cast<int>(std::floor((std::max({a.x(), b.x(), c.x()}) - low.x()) / h)));
    const int j0 =
        std::max(0, static_cast<int>(std::ceil((std::min({a.y(), b.y(), c.y()}) - low.y()) / h)));
    const int j1 = std::min(
        grid.ny - 1, static_cast<int>(std::floor((std::max({a.y(), b.y(), c.y()}) - low.y()) / h)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const double x = low.x() + i * h, y = low.y() + j * h;
        const double l1 = ((x - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (y - a.y())) / det;
        const double l2 = ((b.x() - a.x()) * (y - a.y()) - (x - a.x()) * (b.y() - a.y())) / det;
        if (l1 < -1e-12 || l2 < -1e-12 || l1 + l2 > 1.0 + 1e-12) continue;
        const double z = a.z() + l1 * (b.z() - a.z()) + l2 * (c.z() - a.z());
        grid.at(i, j) = std::max(grid.at(i, j), z);
      }
    }
  }

  // Closing with the disc: the heights bridge gaps narrower than the face, and so does the
  // coverage, without growing past the rim.
  std::vector<std::pair<int, int>> disc;
  const int r = static_cast<int>(std::floor(params.bridge_radius_m / h));
  for (int dj = -r; dj <= r; ++dj) {
    for (int di = -r; di <= r; ++di) {
      if (di * di + dj * dj <= r * r) disc.emplace_back(di, dj);
    }
  }
  std::vector<char> covered(grid.h.size());
  for (std::size_t k = 0; k < grid.h.size(); ++k) covered[k] = grid.h[k] != kNone;
  const std::vector<char> mask = closeMask(covered, grid.nx, grid.ny, disc);
  Grid closed = morph(morph(grid, disc, true), disc, false);

  // Gaussian smoothing over the covered cells (normalised convolution, separable).
  if (params.smoothing_m > 0.0) {
    const int radius = static_cast<int>(std::ceil(3.0 * params.smoothing_m / h));
    std::vector<double> kernel(static_cast<std::size_t>(radius) + 1);
    for (int k = 0; k <= radius; ++k) {
      const double t = k * h / params.smoothing_m;
      kernel[static_cast<std::size_t>(k)] = std::exp(-0.5 * t * t);
    }
    std::vector<double> value(grid.h.size(), 0.0), weight(grid.h.size(), 0.0);
    for (std::size_t k = 0; k < grid.h.size(); ++k) {
      if (mask[k] && closed.h[k] != kNone) {
        value[k] = closed.h[k];
        weight[k] = 1.0;
      }
    }
    auto blur = [&](std::vector<double>& field, bool along_x) {
      std::vector<double> out(field.size(), 0.0);
      for (int j = 0; j < grid.ny; ++j) {
        for (int i = 0; i < grid.nx; ++i) {
          double sum = 0.0;
          for (int k = -radius; k <= radius; ++k) {
            const int a = along_x ? i + k : i, b = along_x ? j : j + k;
            if (a < 0 || b < 0 || a >= grid.nx || b >= grid.ny) continue;
            sum += kernel[static_cast<std::size_t>(std::abs(k))] *
                   field[static_cast<std::size_t>(b) * grid.nx + a];
          }
          out[static_cast<std::size_t>(j) * grid.nx + i] = sum;
        }
      }
      field = std::move(out);
    };
    blur(value, true);
    blur(value, false);
    blur(weight, true);
    blur(weight, false);
    for (std::size_t k = 0; k < grid.h.size(); ++k) {
      if (mask[k] && closed.h[k] != kNone && weight[k] > 0.0) closed.h[k] = value[k] / weight[k];
    }
  }

  // Triangulate the cells with four covered corners (counter-clockwise seen from +w).
  envelope = geometry::TriangleMesh{};
  std::vector<int> index(grid.h.size(), -1);
  auto ok = [&](int i, int j) {
    const std::size_t k = static_cast<std::size_t>(j) * grid.nx + i;
    return mask[k] && closed.h[k] != kNone;
  };
  auto vertexAt = [&](int i, int j) {
    const std::size_t k = static_cast<std::size_t>(j) * grid.nx + i;
    if (index[k] < 0) {
      index[k] = static_cast<int>(envelope.vertices.size());
      envelope.vertices.push_back((low.x() + i * h) * u + (low.y() + j * h) * v + closed.h[k] * w);
    }
    return index[k];
  };
  for (int j = 0; j + 1 < grid.ny; ++j) {
    for (int i = 0; i + 1 < grid.nx; ++i) {
      if (!(ok(i, j) && ok(i + 1, j) && ok(i, j + 1) && ok(i + 1, j + 1))) continue;
      const int a = vertexAt(i, j), b = vertexAt(i + 1, j);
      const int c = vertexAt(i + 1, j + 1), d = vertexAt(i, j + 1);
      envelope.triangles.emplace_back(a, b, c);
      envelope.triangles.emplace_back(a, c, d);
    }
  }
  if (envelope.triangles.empty()) {
    return "envelope: no grid cell of spacing_m " + std::to_string(h) + " is covered";
  }
  return std::nullopt;
}

}  // namespace ius::surface
