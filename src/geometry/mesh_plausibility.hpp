#pragma once
// Plausibility of a mesh that passed validateMesh(): does it look like the tissue surface the
// probe is to scan? validateMesh() only proves the numbers are usable (finite, in range, no
// degenerate triangle); a flipped, vertical, 0.1 mm, 1000x too large, disconnected, closed,
// unwelded or non-manifold mesh passes it and would become the controller's surface. These
// checks refuse such meshes before the swap-in, against what is expected of the scene: the up
// direction (the localised plane's normal if known, else the table's +z), where the tissue may
// be (the robot workspace, the localised plane centre) and the board's scan region (size).
//
// checkPlausibility() returns std::nullopt or one message naming the first failed check and the
// measured value against its limit, e.g.
//   "plausibility: soup: 0 of 300 edges shared by two triangles (need >= 50%): unwelded"
// Off the RT path (allocates; about 30 ms for 100k triangles).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstddef>
#include <optional>
#include <string>

#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

struct PlausibilityLimits {
  // Expected outward normal of the tissue surface (unit or not; not zero).
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  // Size: the largest bounding-box side must lie in [min_extent_m, max_extent_m], the area must
  // be at least min_area_m2. Defaults: a 4 cm scan-region radius (a quarter of its disc as
  // area) and 0.5 m, about a head; a brain in mm read as m is 1000x over.
  double min_extent_m = 0.04;
  double min_area_m2 = 1.25e-3;
  double max_extent_m = 0.5;
  // Placement: the bounding-box centre inside this box (the robot workspace), if given ...
  std::optional<Eigen::AlignedBox3d> workspace;
  // ... and within max_centre_offset_m of the localised plane centre, if known.
  std::optional<Eigen::Vector3d> expected_centre;
  double max_centre_offset_m = 0.25;
  // Welding: at least this fraction of the distinct edges is shared by two triangles (a welded
  // open mesh shares all but its rim; triangle soup shares none).
  double min_shared_edge_fraction = 0.5;
  // Edges in three or more triangles (non-manifold), and interior edges both of whose triangles
  // run them the same way (inconsistent winding: part of the surface is flipped).
  std::size_t max_non_manifold_edges = 0;
  std::size_t max_inconsistent_edges = 0;
  // A closed (watertight) mesh has no rim to scan from, and the chart cannot flatten it: refused
  // until the chart can cut the scan region out of it (issue 14).
  bool refuse_closed = true;
  // Connectivity: edge-connected components with at least this fraction of the area count as
  // pieces; more than one piece is refused (smaller specks are tolerated).
  double significant_component_fraction = 0.01;
  // Orientation. A face is vertical when |n . up| < vertical_face_cos (0.5: more than 60 deg
  // from up); a mesh with more than max_vertical_area_fraction of its area vertical is a wall.
  double vertical_face_cos = 0.5;
  double max_vertical_area_fraction = 0.75;
  // The area-weighted mean of n . up must be at least this (negative: flipped normals).
  double min_up_alignment = 0.2;
};

// What the checks measure (for reports and tuning).
struct MeshPlausibilityFigures {
  std::size_t triangles = 0;
  double extent_m = 0.0;  // largest bounding-box side
  double area_m2 = 0.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // bounding-box centre
  std::size_t edges = 0;                             // distinct (undirected) edges
  std::size_t shared_edges = 0;                      // in two or more triangles
  std::size_t boundary_edges = 0;                    // in one triangle
  std::size_t non_manifold_edges = 0;                // in three or more triangles
  std::size_t inconsistent_edges = 0;                // in two triangles, run the same way
  std::size_t components = 0;                        // edge-connected
  std::size_t significant_components = 0;
  double largest_component_fraction = 0.0;  // of the area
  double vertical_area_fraction = 0.0;
  double up_alignment = 0.0;  // area-weighted mean of n . up
};

// The likely unit error of a mesh whose largest side is `extent_m` "metres" against the expected
// range: the first of millimetres, centimetres, inches (x 0.001, 0.01, 0.0254), or metres
// scaled twice (x 1000), that brings it into [min_extent_m, max_extent_m], as
// "likely millimetres: x 0.001 gives 0.166 m"; empty if none does.
std::string likelyUnitError(double extent_m, double min_extent_m, double max_extent_m);

// Measures a validated mesh against `up` (normalised here) and the significance fraction.
MeshPlausibilityFigures measurePlausibility(const TriangleMesh& mesh, const Eigen::Vector3d& up,
                                            double significant_component_fraction = 0.01,
                                            double vertical_face_cos = 0.5);

// Checks a validated mesh; nullopt if plausible, else "plausibility: <check>: <value> ...".
// `figures`, if given, receives the measurements (also when a check fails).
std::optional<std::string> checkPlausibility(const TriangleMesh& mesh,
                                             const PlausibilityLimits& limits = {},
                                             MeshPlausibilityFigures* figures = nullptr);

}  // namespace ius::geometry
