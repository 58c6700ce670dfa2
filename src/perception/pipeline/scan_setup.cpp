#include "perception/pipeline/scan_setup.hpp"

#include <vector>

#include "perception/fusion/marching_cubes.hpp"

namespace ius::perception {

Eigen::Isometry3d surveyCameraPose(const Eigen::Vector3d& target, double height_m,
                                   double setback_m) {
  const Eigen::Vector3d eye = target + Eigen::Vector3d(-setback_m, 0, height_m);
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY());
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << x, z.cross(x), z;
  pose.translation() = eye;
  return pose;
}

TsdfRoi fusionRoiFromMarkers(const PlaneEstimate& plane, double marker_size_m, RoiBounds bounds) {
  std::vector<Eigen::Vector3d> corners;
  for (const auto& m : plane.markers)
    corners.insert(corners.end(), m.corners.begin(), m.corners.end());
  bounds.margin_m -= marker_size_m;
  return roiFromMarkerQuad(corners, plane.centre, plane.normal, bounds);
}

Obstacles roiObstacles(const PlaneEstimate& plane, const TsdfRoi& roi) {
  Obstacles o;
  o.table_point = plane.centre;
  o.table_normal = plane.normal;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d unit(corner & 1, (corner >> 1) & 1, (corner >> 2) & 1);
    o.phantom_box.extend(roi.base_T_grid * Eigen::Vector3d(unit.cwiseProduct(roi.size_m)));
  }
  return o;
}

FusedMesh meshFromVolume(const TsdfVolume& volume, const PlaneEstimate& plane, double voxel_m,
                         double table_band_m, int triangle_budget) {
  FusedMesh fused;
  const Mesh raw = extractSurface(volume);
  fused.raw_triangles = static_cast<int>(raw.triangles.size());
  CleaningOptions cleaning;
  cleaning.plane_point = plane.centre;
  cleaning.plane_normal = plane.normal;
  cleaning.table_band_m = table_band_m;
  cleaning.triangle_budget = triangle_budget;
  cleaning.min_triangle_area_m2 = minTriangleArea(voxel_m);
  fused.mesh = cleanPhantomMesh(raw, cleaning, &fused.cleaning);
  fused.mesh_rgb = sampleVertexColours(volume, fused.mesh);
  return fused;
}

MeshErrorReport errorAboveTable(const Mesh& mesh, const Mesh& phantom,
                                const Eigen::Vector3d& true_centre,
                                const Eigen::Vector3d& true_normal) {
  return meshError(mesh, phantom, [&](const Eigen::Vector3d& p) {
    return (p - true_centre).dot(true_normal) > 0.003;
  });
}

}  // namespace ius::perception
