#include "control/surface/surface_chart.hpp"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>

#include "control/surface/tangent_smoothing.hpp"

namespace ius::surface {

namespace {

using geometry::TriangleMesh;

const Eigen::Vector3d& vertex(const TriangleMesh& mesh, int t, int k) {
  return mesh.vertices[static_cast<std::size_t>(mesh.triangles[static_cast<std::size_t>(t)][k])];
}

// Triangle t in its own plane: corner 0 at the origin, edge 01 along x; and the 3D axes.
struct FlatTriangle {
  Eigen::Vector2d x[3];
  Eigen::Matrix<double, 3, 2> axes;  // columns: in-plane unit x, unit y (3D)
};

FlatTriangle flatten(const TriangleMesh& mesh, int t) {
  const Eigen::Vector3d& a = vertex(mesh, t, 0);
  const Eigen::Vector3d e01 = vertex(mesh, t, 1) - a;
  const Eigen::Vector3d e02 = vertex(mesh, t, 2) - a;
  const Eigen::Vector3d n = e01.cross(e02).normalized();
  FlatTriangle flat;
  flat.axes.col(0) = e01.normalized();
  flat.axes.col(1) = n.cross(flat.axes.col(0));
  flat.x[0] = Eigen::Vector2d::Zero();
  flat.x[1] = flat.axes.transpose() * e01;
  flat.x[2] = flat.axes.transpose() * e02;
  return flat;
}

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

// Differential of the chart on a triangle: maps in-plane coordinates to s.
Eigen::Matrix2d chartJacobian(const FlatTriangle& flat, const Eigen::Vector2d u[3]) {
  Eigen::Matrix2d dx, du;
  dx << flat.x[1] - flat.x[0], flat.x[2] - flat.x[0];
  du << u[1] - u[0], u[2] - u[0];
  return du * dx.inverse();
}

// Closest point on triangle by exhaustive candidates (build time only, not the RT query).
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                  Eigen::Vector3d& barycentric) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double n2 = n.squaredNorm();
  const Eigen::Vector3d q = p - n * (n.dot(p - a) / n2);
  const double l0 = n.dot((b - q).cross(c - q)) / n2;
  const double l1 = n.dot((c - q).cross(a - q)) / n2;
  const double l2 = 1.0 - l0 - l1;
  if (l0 >= 0 && l1 >= 0 && l2 >= 0) {
    barycentric = Eigen::Vector3d(l0, l1, l2);
    return q;
  }
  double best = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_point = a;
  const Eigen::Vector3d corners[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d& s = corners[k];
    const Eigen::Vector3d e = corners[(k + 1) % 3] - s;
    const double tau = std::clamp((p - s).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector3d point = s + tau * e;
    if ((p - point).squaredNorm() < best) {
      best = (p - point).squaredNorm();
      best_point = point;
      barycentric.setZero();
      barycentric[k] = 1.0 - tau;
      barycentric[(k + 1) % 3] = tau;
    }
  }
  return best_point;
}

// Union-find over vertices, to pin one vertex per connected component.
int findRoot(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) {
    parent[static_cast<std::size_t>(i)] =
        parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(i)])];
    i = parent[static_cast<std::size_t>(i)];
  }
  return i;
}

}  // namespace

ChartDistortion chartDistortion(const TriangleMesh& mesh, const std::vector<Eigen::Vector2d>& s,
                                int t) {
  const FlatTriangle flat = flatten(mesh, t);
  const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
  const Eigen::Vector2d u[3] = {s[static_cast<std::size_t>(tri[0])],
                                s[static_cast<std::size_t>(tri[1])],
                                s[static_cast<std::size_t>(tri[2])]};
  const Eigen::Matrix2d j = chartJacobian(flat, u);
  // Closed-form singular values of a 2x2 matrix.
  const double e = 0.5 * (j(0, 0) + j(1, 1)), f = 0.5 * (j(0, 0) - j(1, 1));
  const double g = 0.5 * (j(1, 0) + j(0, 1)), h = 0.5 * (j(1, 0) - j(0, 1));
  const double q = std::hypot(e, h), r = std::hypot(f, g);
  ChartDistortion d;
  d.sigma_max = q + r;
  d.sigma_min = std::abs(q - r);
  d.flipped = j.determinant() <= 0.0;
  return d;
}

std::optional<std::string> buildChart(const TriangleMesh& mesh, const ChartParams& params,
                                      SurfaceChart& chart) {
  if (!params.origin.allFinite()) return std::string("chart origin is not finite");
  if (!params.s1_direction.allFinite() || params.s1_direction.norm() < 1e-12) {
    return std::string("chart s1_direction is zero or not finite");
  }
  const int n = static_cast<int>(mesh.vertices.size());
  const int m = static_cast<int>(mesh.triangles.size());

  // Per triangle only its in-plane corners 1 and 2 (corner 0 is the origin): the ARAP loops
  // need no more, and 32 instead of 96 bytes per triangle matter at ingest (fresh pages are
  // costly). The axes are recomputed where needed.
  struct PlanarCorners {
    Eigen::Vector2d x1, x2;
  };
  std::vector<PlanarCorners> flats(static_cast<std::size_t>(m));
  std::vector<Eigen::Vector3d> cot(static_cast<std::size_t>(m));  // half cotangent per corner
  Eigen::Vector3d mean_normal = Eigen::Vector3d::Zero();
  for (int t = 0; t < m; ++t) {
    const FlatTriangle flat = flatten(mesh, t);
    flats[static_cast<std::size_t>(t)] = {flat.x[1], flat.x[2]};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d a = flat.x[(k + 1) % 3] - flat.x[k];
      const Eigen::Vector2d b = flat.x[(k + 2) % 3] - flat.x[k];
      cot[static_cast<std::size_t>(t)][k] = 0.5 * a.dot(b) / std::abs(cross2(a, b));
    }
    const Eigen::Vector3d centroid =
        (vertex(mesh, t, 0) + vertex(mesh, t, 1) + vertex(mesh, t, 2)) / 3.0;
    if ((centroid - params.origin).norm() > params.focus_radius) {
      cot[static_cast<std::size_t>(t)] *= params.outside_weight;
    }
    mean_normal +=
        (vertex(mesh, t, 1) - vertex(mesh, t, 0)).cross(vertex(mesh, t, 2) - vertex(mesh, t, 0));
  }
  if (params.projection_normal) {
    if (!(params.projection_normal->allFinite() && params.projection_normal->norm() > 1e-12)) {
      return std::string("chart projection_normal is not a direction");
    }
    mean_normal = params.projection_normal->normalized();
  } else {
    // |sum of area vectors| over the area: 1 for a plane, 0 for any closed surface.
    double area = 0.0;
    for (int t = 0; t < m; ++t) {
      area += (vertex(mesh, t, 1) - vertex(mesh, t, 0))
                  .cross(vertex(mesh, t, 2) - vertex(mesh, t, 0))
                  .norm();
    }
    const double fraction = mean_normal.norm() / area;
    if (!(fraction >= params.min_mean_normal_fraction)) {
      return "the mesh has no facing direction: |mean normal| is " + std::to_string(fraction) +
             " of its area (min_mean_normal_fraction " +
             std::to_string(params.min_mean_normal_fraction) +
             "): a closed or folded surface; cut the scan region out of it first";
    }
    mean_normal.normalize();
  }

  // Snap the origin onto the surface (brute force: build time).
  int origin_triangle = 0;
  Eigen::Vector3d origin_bary(1, 0, 0);
  {
    double best = std::numeric_limits<double>::infinity();
    for (int t = 0; t < m; ++t) {
      Eigen::Vector3d bary;
      const Eigen::Vector3d q = closestOnTriangle(params.origin, vertex(mesh, t, 0),
                                                  vertex(mesh, t, 1), vertex(mesh, t, 2), bary);
      if ((q - params.origin).squaredNorm() < best) {
        best = (q - params.origin).squaredNorm();
        origin_triangle = t;
        origin_bary = bary;
      }
    }
  }

  // Initial guess: orthographic projection along the mean normal.
  Eigen::Vector3d axis1 = params.s1_direction - mean_normal * mean_normal.dot(params.s1_direction);
  if (axis1.norm() < 1e-9) axis1 = mean_normal.unitOrthogonal();
  axis1.normalize();
  const Eigen::Vector3d axis2 = mean_normal.cross(axis1);
  Eigen::MatrixX2d u(n, 2);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d d = mesh.vertices[static_cast<std::size_t>(i)] - params.origin;
    u(i, 0) = d.dot(axis1);
    u(i, 1) = d.dot(axis2);
  }

  // Pin one vertex per connected component (ARAP is translation invariant).
  std::vector<int> parent(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) parent[static_cast<std::size_t>(i)] = i;
  for (const auto& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = findRoot(parent, tri[k]);
      const int b = findRoot(parent, tri[(k + 1) % 3]);
      if (a != b) parent[static_cast<std::size_t>(a)] = b;
    }
  }
  std::vector<int> unknown(static_cast<std::size_t>(n), -1);  // -1: pinned
  {
    std::vector<char> component_pinned(static_cast<std::size_t>(n), 0);
    const int origin_vertex = mesh.triangles[static_cast<std::size_t>(origin_triangle)][0];
    component_pinned[static_cast<std::size_t>(findRoot(parent, origin_vertex))] = 1;
    int next = 0;
    for (int i = 0; i < n; ++i) {
      const int root = findRoot(parent, i);
      if (i == origin_vertex) continue;
      if (!component_pinned[static_cast<std::size_t>(root)]) {
        component_pinned[static_cast<std::size_t>(root)] = 1;
        continue;  // first vertex of another component: pinned
      }
      unknown[static_cast<std::size_t>(i)] = next++;
    }
    if (next == 0) return std::string("mesh too small for a chart");
    // Only the lower triangle: SimplicialLDLT reads no other part. The diagonal is summed
    // densely; the off-diagonal entries (one per triangle corner) go through triplets.
    std::vector<Eigen::Triplet<double>> entries;
    entries.reserve(static_cast<std::size_t>(3 * m + next));
    std::vector<double> diagonal(static_cast<std::size_t>(next), 0.0);
    for (int t = 0; t < m; ++t) {
      const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
      for (int k = 0; k < 3; ++k) {
        const double w = cot[static_cast<std::size_t>(t)][k];
        const int a = unknown[static_cast<std::size_t>(tri[(k + 1) % 3])];
        const int b = unknown[static_cast<std::size_t>(tri[(k + 2) % 3])];
        if (a >= 0) diagonal[static_cast<std::size_t>(a)] += w;
        if (b >= 0) diagonal[static_cast<std::size_t>(b)] += w;
        if (a >= 0 && b >= 0) entries.emplace_back(std::max(a, b), std::min(a, b), -w);
      }
    }
    for (int i = 0; i < next; ++i)
      entries.emplace_back(i, i, diagonal[static_cast<std::size_t>(i)]);
    Eigen::SparseMatrix<double> laplacian(next, next);
    laplacian.setFromTriplets(entries.begin(), entries.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
    solver.compute(laplacian);
    if (solver.info() != Eigen::Success) {
      return std::string("chart: cotan Laplacian factorisation failed");
    }

    Eigen::MatrixX2d rhs(next, 2);
    Eigen::MatrixX2d solution(next, 2);
    double previous_energy = std::numeric_limits<double>::infinity();
    chart.iterations = 0;
    for (int iteration = 0; iteration < params.max_iterations; ++iteration) {
      // Local step: the best rotation per triangle and the energy of the current u; in the
      // same pass the global step's right-hand side for those rotations (discarded if the
      // energy shows convergence).
      double energy = 0.0;
      rhs.setZero();
      for (int t = 0; t < m; ++t) {
        const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
        const PlanarCorners& corners = flats[static_cast<std::size_t>(t)];
        const Eigen::Vector2d x[3] = {Eigen::Vector2d::Zero(), corners.x1, corners.x2};
        const Eigen::Vector3d& w = cot[static_cast<std::size_t>(t)];
        Eigen::Vector2d du[3], dx[3];
        Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();
        for (int k = 0; k < 3; ++k) {
          const int i = (k + 1) % 3, j = (k + 2) % 3;
          du[k] = (u.row(tri[i]) - u.row(tri[j])).transpose();
          dx[k] = x[i] - x[j];
          covariance.noalias() += w[k] * du[k] * dx[k].transpose();
        }
        // The rotation closest to the covariance: angle atan2(c10 - c01, c00 + c11), taken as
        // the normalised vector instead of atan2, cos and sin.
        const double along = covariance(0, 0) + covariance(1, 1);
        const double across = covariance(1, 0) - covariance(0, 1);
        const double length = std::hypot(along, across);
        const double cosine = length > 0.0 ? along / length : 1.0;
        const double sine = length > 0.0 ? across / length : 0.0;
        Eigen::Matrix2d r;
        r << cosine, -sine, sine, cosine;
        for (int k = 0; k < 3; ++k) {
          const Eigen::Vector2d rotated = r * dx[k];
          energy += w[k] * (du[k] - rotated).squaredNorm();
          // Global step: L u = b with pinned vertices moved to the right-hand side.
          const int vi = tri[(k + 1) % 3], vj = tri[(k + 2) % 3];
          const Eigen::Vector2d rij = w[k] * rotated;
          const int ai = unknown[static_cast<std::size_t>(vi)];
          const int bj = unknown[static_cast<std::size_t>(vj)];
          if (ai >= 0) {
            rhs.row(ai) += rij.transpose();
            if (bj < 0) rhs.row(ai) += w[k] * u.row(vj);
          }
          if (bj >= 0) {
            rhs.row(bj) -= rij.transpose();
            if (ai < 0) rhs.row(bj) += w[k] * u.row(vi);
          }
        }
      }
      if (previous_energy - energy < params.relative_tolerance * previous_energy) break;
      previous_energy = energy;
      solution = solver.solve(rhs);
      for (int i = 0; i < n; ++i) {
        const int a = unknown[static_cast<std::size_t>(i)];
        if (a >= 0) u.row(i) = solution.row(a);
      }
      ++chart.iterations;
    }
  }

  // Place the chart: the origin point maps to (0, 0); the projected s1_direction to +s1.
  const Eigen::Vector3i& origin_tri = mesh.triangles[static_cast<std::size_t>(origin_triangle)];
  Eigen::Vector2d origin_s = Eigen::Vector2d::Zero();
  Eigen::Vector2d corner_s[3];
  for (int k = 0; k < 3; ++k) {
    corner_s[k] = u.row(origin_tri[k]).transpose();
    origin_s += origin_bary[k] * corner_s[k];
  }
  const FlatTriangle origin_flat = flatten(mesh, origin_triangle);
  const Eigen::Vector2d direction_chart =
      chartJacobian(origin_flat, corner_s) * (origin_flat.axes.transpose() * params.s1_direction);
  if (direction_chart.norm() < 1e-12) {
    return std::string("chart s1_direction is normal to the surface at the origin");
  }
  const double angle = std::atan2(direction_chart.y(), direction_chart.x());
  Eigen::Matrix2d unrotate;
  unrotate << std::cos(angle), std::sin(angle), -std::sin(angle), std::cos(angle);
  chart.s.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    chart.s[static_cast<std::size_t>(i)] = unrotate * (u.row(i).transpose() - origin_s);
  }

  // Per-vertex chart directions: area-weighted mean of the triangles' dp/ds columns.
  std::vector<Eigen::Vector3d> d1(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> d2(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  std::vector<Eigen::Vector3d> normal_sum(static_cast<std::size_t>(n), Eigen::Vector3d::Zero());
  chart.flipped_triangles = 0;
  for (int t = 0; t < m; ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
    const FlatTriangle flat = flatten(mesh, t);
    const Eigen::Vector2d su[3] = {chart.s[static_cast<std::size_t>(tri[0])],
                                   chart.s[static_cast<std::size_t>(tri[1])],
                                   chart.s[static_cast<std::size_t>(tri[2])]};
    const Eigen::Matrix2d j = chartJacobian(flat, su);
    if (j.determinant() <= 0.0) ++chart.flipped_triangles;
    const Eigen::Matrix<double, 3, 2> dp_ds = flat.axes * j.inverse();
    const double area = 0.5 * std::abs(cross2(flat.x[1], flat.x[2]));
    const Eigen::Vector3d face_normal = flat.axes.col(0).cross(flat.axes.col(1));
    for (int k = 0; k < 3; ++k) {
      d1[static_cast<std::size_t>(tri[k])] += area * dp_ds.col(0);
      d2[static_cast<std::size_t>(tri[k])] += area * dp_ds.col(1);
      normal_sum[static_cast<std::size_t>(tri[k])] += area * face_normal;
    }
  }
  chart.direction1.resize(static_cast<std::size_t>(n));
  chart.direction2.resize(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < static_cast<std::size_t>(n); ++i) {
    normal_sum[i].normalize();
    const Eigen::Vector3d& nrm = normal_sum[i];
    chart.direction1[i] = (d1[i] - nrm * nrm.dot(d1[i])).normalized();
    chart.direction2[i] = (d2[i] - nrm * nrm.dot(d2[i])).normalized();
  }
  smoothTangentField(mesh.vertices, normal_sum, params.direction_smoothing_m, chart.direction1);
  smoothTangentField(mesh.vertices, normal_sum, params.direction_smoothing_m, chart.direction2);
  return std::nullopt;
}

}  // namespace ius::surface
