#pragma once
// The region to be scanned, cut out of whatever mesh arrives: a closed surface (a whole brain,
// an ellipsoid), several sheets (a skull cap over the cortex), or a scan wider than the probe
// can reach. The chart and the orientation field are built only over this region, because a
// closed or multi-sheet surface has no mean normal to flatten along, and smoothing mixes normals
// from opposite sides.
//
// The region grows from the triangle under the chart origin across shared edges and keeps every
// triangle whose centroid is within `radius_m` of the origin and whose normal is within
// `max_angle_deg` of the facing direction. Facing is the given direction (the localised plane's
// normal, or the camera's view reversed) or else the area-weighted mean normal of the triangles
// reached within `facing_radius_m` of the origin. Only distances, angles and edge adjacency are
// used: the region moves exactly with the mesh under a rigid motion. Off the RT path.
#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "geometry/triangle_mesh.hpp"

namespace ius::surface {

struct ScanRegionParams {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // m, snapped to the closest triangle
  std::optional<Eigen::Vector3d> facing;             // unit or not, not zero
  double radius_m = std::numeric_limits<double>::infinity();
  double max_angle_deg = 180.0;  // 180: no facing test
  double facing_radius_m = 0.01;
};

struct ScanRegion {
  geometry::TriangleMesh mesh;       // the region, its vertices renumbered
  std::vector<int> source_vertex;    // per region vertex, its index in the input mesh
  std::vector<int> source_triangle;  // per region triangle, its index in the input mesh
  Eigen::Vector3d facing = Eigen::Vector3d::UnitZ();  // unit: the direction the region faces
  std::size_t dropped_triangles = 0;                  // input triangles outside the region
};

// `mesh` must be valid (validateMesh). Returns an error naming the parameter or the reason
// when no region can be cut (e.g. the facing direction is no direction).
std::optional<std::string> cutScanRegion(const geometry::TriangleMesh& mesh,
                                         const ScanRegionParams& params, ScanRegion& region);

}  // namespace ius::surface
