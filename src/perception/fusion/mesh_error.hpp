#pragma once
// Accuracy of a reconstructed mesh against the ground-truth surface.
#include <functional>

#include "perception/core/mesh.hpp"

namespace ius::perception {

struct MeshErrorReport {
  double rms_m = 0.0;  // reconstructed vertices to ground truth
  double p95_m = 0.0;
  double max_m = 0.0;
  double coverage = 0.0;  // fraction of ground-truth samples within coverage_distance of the mesh
  int samples = 0;
  int gt_samples = 0;
};

// gt_region selects the ground-truth vertices that count for coverage (the scanning region).
MeshErrorReport meshError(const Mesh& reconstructed, const Mesh& ground_truth,
                          const std::function<bool(const Eigen::Vector3d&)>& gt_region,
                          double coverage_distance_m = 0.002);

}  // namespace ius::perception
