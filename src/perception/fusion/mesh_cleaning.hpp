#pragma once
// Turns the raw iso-surface into the phantom mesh: drops the table (everything within a band of
// the marker plane), keeps the largest connected component, fills small holes and decimates to a
// triangle budget by vertex clustering.
#include <string>

#include "perception/core/mesh.hpp"

namespace ius::perception {

struct CleaningOptions {
  Eigen::Vector3d plane_point = Eigen::Vector3d::Zero();
  Eigen::Vector3d plane_normal = Eigen::Vector3d::UnitZ();  // toward the phantom side
  double table_band_m = 0.002;  // triangles whose centroid is lower than this are the table
  int max_hole_edges = 40;      // boundary loops up to this length are filled
  int triangle_budget = 100000;
};

struct CleaningReport {
  int input_triangles = 0;
  int table_triangles = 0;
  int dropped_component_triangles = 0;
  int holes_filled = 0;
  int output_triangles = 0;
  double cluster_cell_m = 0.0;  // 0 = no decimation was needed
  std::string summary() const;
};

Mesh cleanPhantomMesh(const Mesh& raw, const CleaningOptions& options,
                      CleaningReport* report = nullptr);

// Helpers, exposed for tests.
Mesh largestComponent(const Mesh& mesh);
int fillSmallHoles(Mesh& mesh, int max_hole_edges);
Mesh clusterDecimate(const Mesh& mesh, double cell_m);
Mesh compact(const Mesh& mesh);  // drops unreferenced vertices
int boundaryEdgeCount(const Mesh& mesh);

}  // namespace ius::perception
