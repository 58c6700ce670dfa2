#pragma once
// Surface coordinates (s1, s2) in metres: a near-isometric parameterisation of the mesh by
// As-Rigid-As-Possible flattening (Liu et al. 2008 local/global; cotan Laplacian prefactored
// once with Eigen's SimplicialLDLT), initialised by projection on the plane normal to the
// mesh's mean normal. The caller places the chart: `origin` (snapped to the closest surface
// point) becomes s = (0, 0) and `s1_direction` (projected on the tangent plane there) becomes
// the s1 axis; (s1, s2, normal) is right-handed. Off the RT path.
#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace ius::surface {

struct ChartParams {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();         // m, snapped onto the surface
  Eigen::Vector3d s1_direction = Eigen::Vector3d::UnitX();  // projected on the tangent plane
  // Region of interest (the scanning region): triangles whose centroid is within focus_radius
  // (m) of the origin carry full ARAP weight, the others outside_weight, so the unavoidable
  // distortion of a curved surface goes to the margin instead of the scanning region.
  // Infinity charts the whole mesh uniformly.
  double focus_radius = std::numeric_limits<double>::infinity();
  double outside_weight = 0.02;
  // The initial projection's direction (unit or not): the scan region's facing direction. Unset:
  // the mesh's area-weighted mean normal, which must then be at least min_mean_normal_fraction
  // of the area (a closed surface's is round-off: it is refused, naming the figure).
  std::optional<Eigen::Vector3d> projection_normal;
  double min_mean_normal_fraction = 0.2;
  // ARAP converges fast from the projection: on the dome 4 iterations already meet the
  // [0.9, 1.1] criterion (99.9% of the area); more iterations buy little at 100k triangles.
  int max_iterations = 6;
  // Stop when an iteration lowers the ARAP energy by less than this fraction.
  double relative_tolerance = 1e-5;
  // Gaussian sigma (m) over which the per-vertex chart directions are smoothed (the probe's yaw
  // frame follows direction1; a perceived mesh's facet noise would turn it from vertex to
  // vertex). 0: the one-ring directions as they are.
  double direction_smoothing_m = 0.0;
};

struct SurfaceChart {
  std::vector<Eigen::Vector2d> s;           // per vertex (s1, s2), m
  std::vector<Eigen::Vector3d> direction1;  // per vertex unit tangent along increasing s1
  std::vector<Eigen::Vector3d> direction2;  // per vertex unit tangent along increasing s2
  int iterations = 0;
  int flipped_triangles = 0;  // triangles whose chart image is reversed
};

// Needs a validated mesh. Returns an error message if the chart cannot be built (e.g. the
// origin is not finite, or the Laplacian cannot be factorised).
std::optional<std::string> buildChart(const geometry::TriangleMesh& mesh, const ChartParams& params,
                                      SurfaceChart& chart);

// Singular values of the chart's differential on triangle t (1 = isometric) and its sign.
struct ChartDistortion {
  double sigma_min = 0.0;
  double sigma_max = 0.0;
  bool flipped = false;
};
ChartDistortion chartDistortion(const geometry::TriangleMesh& mesh,
                                const std::vector<Eigen::Vector2d>& s, int t);

}  // namespace ius::surface
