#pragma once
// Turns the raw iso-surface into the phantom mesh: drops the table (everything within a band of
// the marker plane; optional, so any scene can be cleaned), keeps the largest edge-connected
// component, fills small holes and decimates to a triangle budget by vertex clustering.
// Contract: for any input, the output passes the control side's gate as far as the mesh itself
// decides it: validateMesh() (no repeated vertex, no triangle under min_triangle_area_m2, which
// is above validation's 1e-14 m^2) and the plausibility's topology checks (no edge in three or
// more triangles, no inconsistently wound edge, one edge-connected piece). repairForGate()
// removes what breaks them (after the table cut, the hole filling and every decimation).
#include <string>

#include "perception/core/mesh.hpp"

namespace ius::perception {

struct CleaningOptions {
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d plane_normal = Eigen::Vector3d::UnitZ();  // toward the phantom side
  double table_band_m = 0.002;  // triangles whose centroid is lower than this are the table
  int max_hole_edges = 40;      // boundary loops up to this length are filled
  int triangle_budget = 100000;
  bool drop_table = true;               // false: no plane cut (a scene without a table)
  double min_triangle_area_m2 = 1e-13;  // marching cubes' floor at 1 mm (minTriangleArea)
  // Taubin lambda|mu iterations over the cleaned mesh (geometry/taubin_smoothing.hpp): the
  // fusion's facet noise off, the tissue's shape kept. 0: none.
  int smoothing_iterations = 8;
};

struct CleaningReport {
  int input_triangles = 0;
  int table_triangles = 0;
  int dropped_component_triangles = 0;
  int repaired_triangles = 0;  // degenerate, folded or on non-manifold / misoriented edges
  int holes_filled = 0;
  int output_triangles = 0;
  double cluster_cell_m = 0.0;  // 0 = no decimation was needed
  std::string summary() const;
};

Mesh cleanPhantomMesh(const Mesh& raw, const CleaningOptions& options,
                      CleaningReport* report = nullptr);

// Helpers, exposed for tests.
Mesh largestComponent(const Mesh& mesh);  // largest by area, edge-connected
int fillSmallHoles(Mesh& mesh, int max_hole_edges, double min_area_m2 = 1e-13);
// Drops degenerate triangles (area < min_area_m2), all copies of a repeated vertex triple, and
// the triangles on any edge used three or more times or twice in the same direction. Returns the
// number dropped; vertices are left as they are (compact() drops the unused ones).
int repairForGate(Mesh& mesh, double min_area_m2);
Mesh clusterDecimate(const Mesh& mesh, double cell_m);
Mesh compact(const Mesh& mesh);  // drops unreferenced vertices
int boundaryEdgeCount(const Mesh& mesh);

}  // namespace ius::perception
