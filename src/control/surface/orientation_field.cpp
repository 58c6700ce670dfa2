#include "control/surface/orientation_field.hpp"

#include <algorithm>
#include <cmath>
#include <thread>

#include "control/surface/closest_point.hpp"

namespace ius::surface {

namespace {

// The grid stays small whatever the mesh: cells of sigma / 2, at most this many per side.
constexpr int kMaxCellsPerSide = 1024;
// Face placements per key vertex: the face tilts onto the average of the last placement; on the
// real cortex three bring the field within ~1 deg of the fixed point, more buy little.
constexpr int kFacePasses = 3;

struct Grid {
  int nx = 0, ny = 0;
  double cell = 0.0;
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector3d> values;
  Eigen::Vector3d& at(int x, int y) { return values[static_cast<std::size_t>(y * nx + x)]; }
  const Eigen::Vector3d& at(int x, int y) const {
    return values[static_cast<std::size_t>(y * nx + x)];
  }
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

// Area per vertex (a third of each adjacent triangle): the normals' weights.
std::vector<double> vertexAreas(const geometry::TriangleMesh& mesh) {
  std::vector<double> area(mesh.vertices.size(), 0.0);
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const double third = (mesh.vertices[static_cast<std::size_t>(tri[1])] - a)
                             .cross(mesh.vertices[static_cast<std::size_t>(tri[2])] - a)
                             .norm() /
                         6.0;
    for (int k = 0; k < 3; ++k) area[static_cast<std::size_t>(tri[k])] += third;
  }
  return area;
}

// The bounding box of non-empty `coords`.
void bounds(const std::vector<Eigen::Vector2d>& coords, Eigen::Vector2d& low,
            Eigen::Vector2d& high) {
  low = high = coords[0];
  for (const Eigen::Vector2d& s : coords) {
    low = low.cwiseMin(s);
    high = high.cwiseMax(s);
  }
}

// A grid over `coords` (chart coordinates, or the face's rotation of them) with `margin` around
// them, cells of at least `cell` and at most kMaxCellsPerSide per side, zeroed.
Grid gridOver(const std::vector<Eigen::Vector2d>& coords, const Eigen::Vector2d& margin,
              double cell) {
  Eigen::Vector2d low, high;
  bounds(coords, low, high);
  Grid grid;
  const Eigen::Vector2d extent = high - low + 2.0 * margin;
  grid.cell = std::max(cell, extent.maxCoeff() / (kMaxCellsPerSide - 1));
  grid.origin = low - margin;
  grid.nx = std::max(2, static_cast<int>(std::ceil(extent.x() / grid.cell)) + 1);
  grid.ny = std::max(2, static_cast<int>(std::ceil(extent.y() / grid.cell)) + 1);
  grid.values.assign(static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny),
                     Eigen::Vector3d::Zero());
  return grid;
}

void addBilinear(Grid& grid, const Eigen::Vector2d& p, const Eigen::Vector3d& value) {
  int x = 0, y = 0;
  double fx = 0.0, fy = 0.0;
  locate(grid, p, x, y, fx, fy);
  grid.at(x, y) += (1.0 - fx) * (1.0 - fy) * value;
  grid.at(x + 1, y) += fx * (1.0 - fy) * value;
  grid.at(x, y + 1) += (1.0 - fx) * fy * value;
  grid.at(x + 1, y + 1) += fx * fy * value;
}

// The area-weighted normals splatted bilinearly at their coordinates.
void splatNormals(Grid& grid, const std::vector<Eigen::Vector2d>& coords,
                  const std::vector<double>& area, const std::vector<Eigen::Vector3d>& normals) {
  for (std::size_t v = 0; v < coords.size(); ++v) {
    addBilinear(grid, coords[v], area[v] * normals[v]);
  }
}

// The surface itself splatted: each triangle's area over the centroids of its k x k
// subdivision (k so that they lie at most half a cell apart), each with the normal interpolated
// from `normals` at its vertices. A box's edges then cut the surface where it is, not at whole
// vertices: splatted per vertex, a mesh of 1.25 mm edges on 1 mm cells tilts a 40 mm box by a
// degree over 10 mm ridges that average out exactly.
void splatTriangles(Grid& grid, const std::vector<Eigen::Vector2d>& coords,
                    const geometry::TriangleMesh& mesh,
                    const std::vector<Eigen::Vector3d>& normals) {
  constexpr int kMaxSubdivision = 16;
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    const auto a = static_cast<std::size_t>(tri[0]), b = static_cast<std::size_t>(tri[1]),
               c = static_cast<std::size_t>(tri[2]);
    const double area =
        0.5 *
        (mesh.vertices[b] - mesh.vertices[a]).cross(mesh.vertices[c] - mesh.vertices[a]).norm();
    const double longest = std::max({(coords[b] - coords[a]).norm(), (coords[c] - coords[b]).norm(),
                                     (coords[a] - coords[c]).norm()});
    const int k =
        std::clamp(static_cast<int>(std::ceil(longest / (0.5 * grid.cell))), 1, kMaxSubdivision);
    const double weight = area / (k * k);
    auto splat = [&](double u, double v) {
      const double w = 1.0 - u - v;
      const Eigen::Vector2d p = w * coords[a] + u * coords[b] + v * coords[c];
      addBilinear(grid, p, weight * (w * normals[a] + u * normals[b] + v * normals[c]));
    };
    for (int i = 0; i < k; ++i) {
      for (int j = 0; i + j < k; ++j) {
        splat((i + 1.0 / 3.0) / k, (j + 1.0 / 3.0) / k);                     // upright
        if (i + j < k - 1) splat((i + 2.0 / 3.0) / k, (j + 2.0 / 3.0) / k);  // inverted
      }
    }
  }
}

// The blurred sums read back bilinearly and normalised. Where the chart folds distant parts
// together the average may turn away: a vertex keeps its own normal where the average is more
// than acos(min_cos) from it, rather than take a direction the surface does not have there.
std::vector<Eigen::Vector3d> readNormals(const Grid& grid,
                                         const std::vector<Eigen::Vector2d>& coords,
                                         const std::vector<Eigen::Vector3d>& normals,
                                         double min_cos) {
  std::vector<Eigen::Vector3d> out(coords.size());
  for (std::size_t v = 0; v < coords.size(); ++v) {
    int x = 0, y = 0;
    double fx = 0.0, fy = 0.0;
    locate(grid, coords[v], x, y, fx, fy);
    const Eigen::Vector3d sum =
        (1.0 - fx) * (1.0 - fy) * grid.at(x, y) + fx * (1.0 - fy) * grid.at(x + 1, y) +
        (1.0 - fx) * fy * grid.at(x, y + 1) + fx * fy * grid.at(x + 1, y + 1);
    out[v] = sum.norm() > 1e-15 && sum.dot(normals[v]) > min_cos * sum.norm()
                 ? Eigen::Vector3d(sum.normalized())
                 : normals[v];
  }
  return out;
}

// The box kernel of half-width `half_m` on cells of `cell`: each cell weighted by the part of it
// inside [-half, half], so the box's size does not snap to the grid.
std::vector<double> boxKernel(double half_m, double cell) {
  const double half = half_m / cell;
  std::vector<double> kernel(static_cast<std::size_t>(std::ceil(half + 0.5)) + 1);
  for (std::size_t k = 0; k < kernel.size(); ++k)
    kernel[k] = std::clamp(half - (static_cast<double>(k) - 0.5), 0.0, 1.0);
  return kernel;
}

// The face's yaw psi in the chart, as the controller holds the probe (x = cos psi t1 - sin psi
// t2): from `length_direction` against the chart's local directions at the vertex nearest the
// chart origin. 0 when the chart has no local directions.
double faceYawInChart(const SurfaceChart& chart, const Eigen::Vector3d& length_direction) {
  const std::size_t n = chart.s.size();
  if (chart.direction1.size() != n || chart.direction2.size() != n || n == 0) return 0.0;
  std::size_t centre_vertex = 0;
  for (std::size_t v = 1; v < n; ++v) {
    if (chart.s[v].squaredNorm() < chart.s[centre_vertex].squaredNorm()) centre_vertex = v;
  }
  return std::atan2(-length_direction.dot(chart.direction2[centre_vertex]),
                    length_direction.dot(chart.direction1[centre_vertex]));
}

// The normal of the closest feature: on an edge or a vertex its pseudo-normal, so that a sample
// on the crest between two faces does not pick one of them by round-off (the field would then
// not move exactly with the mesh).
const Eigen::Vector3d& featureNormal(const SurfaceModel& model, const SurfacePoint& point) {
  const auto t = static_cast<std::size_t>(point.triangle);
  switch (point.feature) {
    case SurfaceFeature::kEdge:
      return model
          .edge_normals[static_cast<std::size_t>(model.triangle_edges[t][point.feature_index])];
    case SurfaceFeature::kVertex:
      return model
          .vertex_normals[static_cast<std::size_t>(model.mesh.triangles[t][point.feature_index])];
    case SurfaceFeature::kFace:
      break;
  }
  return model.face_normals[t];
}

}  // namespace

std::vector<Eigen::Vector3d> faceAveragedOrientationNormals(
    const geometry::TriangleMesh& mesh, const SurfaceChart& chart,
    const std::vector<Eigen::Vector3d>& normals, const SurfaceModel& tissue,
    const FaceFootprint& face) {
  const std::size_t n = normals.size();
  if (!face.enabled() || chart.s.size() != n || n == 0 || mesh.vertices.size() != n ||
      tissue.mesh.triangles.empty()) {
    return normals;
  }
  // Samples on the face no farther apart than the tissue's facets (a coarser grid aliases the
  // facets' normals: 9 x 3 samples on the 1.5 mm facets of the real cortex are 3.5 deg RMS off
  // the converged average), and not finer than needed.
  const double spacing = std::max(tissue.mean_edge_length, 0.25e-3);
  const int along = std::clamp(static_cast<int>(std::ceil(face.length_m / spacing)), 9, 41);
  const int across = std::clamp(static_cast<int>(std::ceil(face.width_m / spacing)), 3, 13);

  // The average changes over the face's width, not over the mesh's edges: evaluate it at key
  // vertices, one per chart cell of a quarter of the width, and interpolate.
  Eigen::Vector2d low, high;
  bounds(chart.s, low, high);
  Grid keys;
  keys.cell = std::max(0.25 * face.width_m, (high - low).maxCoeff() / (kMaxCellsPerSide - 2));
  keys.origin = low - Eigen::Vector2d::Constant(0.5 * keys.cell);  // cell centres on a lattice
  keys.nx = std::max(2, static_cast<int>(std::ceil((high.x() - keys.origin.x()) / keys.cell)) + 1);
  keys.ny = std::max(2, static_cast<int>(std::ceil((high.y() - keys.origin.y()) / keys.cell)) + 1);
  const std::size_t cells = static_cast<std::size_t>(keys.nx) * static_cast<std::size_t>(keys.ny);
  std::vector<int> key(cells, -1);
  auto cellOf = [&](const Eigen::Vector2d& s, int& x, int& y) {
    x = std::clamp(static_cast<int>(std::floor((s.x() - keys.origin.x()) / keys.cell)), 0,
                   keys.nx - 1);
    y = std::clamp(static_cast<int>(std::floor((s.y() - keys.origin.y()) / keys.cell)), 0,
                   keys.ny - 1);
  };
  auto centreOf = [&](int x, int y) {
    return Eigen::Vector2d(keys.origin + keys.cell * Eigen::Vector2d(x + 0.5, y + 0.5));
  };
  for (std::size_t v = 0; v < n; ++v) {
    int x = 0, y = 0;
    cellOf(chart.s[v], x, y);
    int& k = key[static_cast<std::size_t>(y * keys.nx + x)];
    const Eigen::Vector2d centre = centreOf(x, y);
    if (k < 0 || (chart.s[v] - centre).squaredNorm() <
                     (chart.s[static_cast<std::size_t>(k)] - centre).squaredNorm()) {
      k = static_cast<int>(v);
    }
  }

  // At a key vertex: the face flat on the plane through it, the tissue's closest-point face
  // normals over the face averaged; twice, the second time with the face on the first average
  // (the face tilts to the normal it is aligned with).
  // The face's yaw in the chart (psi, as the controller holds it: x = cos psi t1 - sin psi t2),
  // from length_direction at the vertex nearest the chart origin; each key's face then turns
  // with the chart's local directions, as the held probe does.
  const bool local_yaw = chart.direction1.size() == n && chart.direction2.size() == n;
  const double psi = faceYawInChart(chart, face.length_direction);
  const double cos_psi = std::cos(psi), sin_psi = std::sin(psi);
  // One face placement: the face on the plane through `centre` - depth * normal, with its
  // array at psi to the chart's s1 direction at vertex `v`.
  auto faceAverage = [&](QueryScratch& scratch, std::size_t v, const Eigen::Vector3d& normal) {
    const Eigen::Vector3d direction =
        local_yaw ? Eigen::Vector3d(cos_psi * chart.direction1[v] - sin_psi * chart.direction2[v])
                  : face.length_direction;
    Eigen::Vector3d x_axis = direction - direction.dot(normal) * normal;
    if (x_axis.norm() < 1e-6) x_axis = normal.unitOrthogonal();  // the array along the normal
    x_axis.normalize();
    const Eigen::Vector3d y_axis = normal.cross(x_axis);
    const Eigen::Vector3d centre = mesh.vertices[v] - face.depth_m * normal;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int i = 0; i < along; ++i) {
      for (int j = 0; j < across; ++j) {
        const Eigen::Vector3d sample = centre + ((i + 0.5) / along - 0.5) * face.length_m * x_axis +
                                       ((j + 0.5) / across - 0.5) * face.width_m * y_axis;
        SurfacePoint point;
        if (closestPoint(tissue, scratch, sample, point)) sum += featureNormal(tissue, point);
      }
    }
    return sum.norm() > 1e-12 && sum.dot(normal) > 0.0 ? Eigen::Vector3d(sum.normalized()) : normal;
  };
  keys.values.assign(cells, Eigen::Vector3d::Zero());
  // The keys on two threads (ingest is off the RT path; each has its own query scratch).
  auto evaluateKeys = [&](std::size_t first, std::size_t step) {
    QueryScratch scratch;
    for (std::size_t c = first; c < cells; c += step) {
      if (key[c] < 0) continue;
      const auto v = static_cast<std::size_t>(key[c]);
      Eigen::Vector3d r = normals[v];
      for (int pass = 0; pass < kFacePasses; ++pass) {
        const Eigen::Vector3d next = faceAverage(scratch, v, r);
        const bool settled = (next - r).norm() < 1e-3;
        r = next;
        if (settled) break;
      }
      keys.values[c] = r;
    }
  };
  {
    // Rows interleaved: both threads walk the surface in order (warm query starts).
    std::thread second([&] { evaluateKeys(1, 2); });
    evaluateKeys(0, 2);
    second.join();
  }

  // Each vertex: the key values at the four surrounding cell centres, bilinearly (empty cells
  // carry no weight; the sum of unit normals is normalised).
  std::vector<Eigen::Vector3d> averaged(n);
  for (std::size_t v = 0; v < n; ++v) {
    const Eigen::Vector2d g = (chart.s[v] - keys.origin) / keys.cell - Eigen::Vector2d(0.5, 0.5);
    const int x0 = static_cast<int>(std::floor(g.x())), y0 = static_cast<int>(std::floor(g.y()));
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (int dy = 0; dy <= 1; ++dy) {
      for (int dx = 0; dx <= 1; ++dx) {
        const int x = x0 + dx, y = y0 + dy;
        if (x < 0 || y < 0 || x >= keys.nx || y >= keys.ny) continue;
        const double w =
            (dx ? g.x() - x0 : 1.0 - (g.x() - x0)) * (dy ? g.y() - y0 : 1.0 - (g.y() - y0));
        sum += w * keys.at(x, y);
      }
    }
    // A vertex with no key around it, or an average turned away from its own normal (a fold
    // of the chart), keeps the input normal.
    averaged[v] = sum.norm() > 1e-9 && sum.dot(normals[v]) > 0.0 ? Eigen::Vector3d(sum.normalized())
                                                                 : normals[v];
  }
  return averaged;
}

std::vector<Eigen::Vector3d> boxAveragedOrientationNormals(
    const geometry::TriangleMesh& mesh, const SurfaceChart& chart,
    const std::vector<Eigen::Vector3d>& normals, const FaceFootprint& face) {
  const std::size_t n = normals.size();
  if (!face.enabled() || chart.s.size() != n || n == 0 || mesh.vertices.size() != n) return normals;
  // The grid's axes along the face's array and across it: the box is then separable.
  const double psi = faceYawInChart(chart, face.length_direction);
  const Eigen::Vector2d along(std::cos(psi), -std::sin(psi)), across(std::sin(psi), std::cos(psi));
  std::vector<Eigen::Vector2d> coords(n);
  for (std::size_t v = 0; v < n; ++v)
    coords[v] = Eigen::Vector2d(chart.s[v].dot(along), chart.s[v].dot(across));
  // Cells of a twelfth of the width (1 mm for a 12 mm face): the box edges move smoothly.
  Grid grid = gridOver(
      coords, 0.5 * Eigen::Vector2d(face.length_m, face.width_m) + Eigen::Vector2d::Constant(1e-3),
      face.width_m / 12.0);
  splatTriangles(grid, coords, mesh, normals);
  blurAxis(grid, boxKernel(0.5 * face.length_m, grid.cell), true);
  blurAxis(grid, boxKernel(0.5 * face.width_m, grid.cell), false);
  return readNormals(grid, coords, normals, 0.0);
}

std::vector<Eigen::Vector3d> smoothOrientationNormals(const geometry::TriangleMesh& mesh,
                                                      const SurfaceChart& chart,
                                                      const std::vector<Eigen::Vector3d>& normals,
                                                      double sigma_m) {
  if (!(sigma_m > 0.0) || chart.s.size() != normals.size() || normals.empty()) return normals;
  Grid grid = gridOver(chart.s, Eigen::Vector2d::Constant(3.0 * sigma_m), 0.5 * sigma_m);
  splatNormals(grid, chart.s, vertexAreas(mesh), normals);
  const int radius = static_cast<int>(std::ceil(3.0 * sigma_m / grid.cell));
  std::vector<double> kernel(static_cast<std::size_t>(radius) + 1);
  for (int k = 0; k <= radius; ++k) {
    const double r = k * grid.cell / sigma_m;
    kernel[static_cast<std::size_t>(k)] = std::exp(-0.5 * r * r);
  }
  blurAxis(grid, kernel, true);
  blurAxis(grid, kernel, false);
  return readNormals(grid, chart.s, normals, 0.5);
}

}  // namespace ius::surface
