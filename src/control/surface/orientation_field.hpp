#pragma once
// The orientation field: per-vertex unit normals that set the desired probe orientation, smoothed
// over the probe's footprint. A linear probe face is centimetres long; aligning it to the normal
// of a millimetre-scale sulcus wall is meaningless and, through the position dependence of R_d in
// J_rho, turns every small orientation error into a large tangential force (curvature x K_eps x
// eps). The sign of d and the contact geometry keep the exact mesh; only the orientation uses
// this field. The builds: an isotropic Gaussian (smoothOrientationNormals), and the normal
// averaged over the probe's rectangular face, either of the surface's normals over the face's
// area (boxAveragedOrientationNormals) or of the tissue under a face resting on it
// (faceAveragedOrientationNormals); the board selects them with scan.orientation_face_*, and
// both start from the Gaussian one. All are per-vertex arrays built at ingest, off the RT path;
// the RT query only interpolates them.
#include <Eigen/Core>
#include <vector>

#include "control/surface/face_footprint.hpp"
#include "control/surface/surface_chart.hpp"
#include "control/surface/surface_model.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ius::surface {

// Gaussian smoothing of the area-weighted vertex normals with standard deviation `sigma_m`
// (metres, measured along the surface): the normals are splatted on a regular grid in chart
// coordinates (near-isometric, so grid distance ~ geodesic distance), blurred separably and read
// back bilinearly. sigma_m <= 0 returns the input normals unchanged.
std::vector<Eigen::Vector3d> smoothOrientationNormals(const geometry::TriangleMesh& mesh,
                                                      const SurfaceChart& chart,
                                                      const std::vector<Eigen::Vector3d>& normals,
                                                      double sigma_m);

// The surface's normal averaged over the probe face's rectangle (FaceFootprint::Model::kArea): the
// area-weighted `normals` are splatted on a chart grid whose axes follow the face (its yaw psi to
// the chart's s1 direction taken at the chart origin, as in faceAveragedOrientationNormals), box-
// filtered over length_m x width_m (two running passes) and read back bilinearly. This is what a
// face-averaged truth over a height field measures (the mean of the normals under the face),
// anisotropic as the face is, in milliseconds for a 100k-triangle mesh. Over a fold narrower
// than the face it includes the fold's walls, which a face resting on the crowns does not touch
// (the kResting model below). A disabled face returns `normals` unchanged.
std::vector<Eigen::Vector3d> boxAveragedOrientationNormals(
    const geometry::TriangleMesh& mesh, const SurfaceChart& chart,
    const std::vector<Eigen::Vector3d>& normals, const FaceFootprint& face);

// The orientation a flat probe face can have: the tissue's normal averaged over the face, as the
// closed-loop figures measure alignment (sim::procedure ClosedLoopRig::faceAveragedTissueNormal):
// with the face flat on the plane through a vertex (depth_m below it), the face normals of the
// tissue's closest points to a grid of samples on it (spacing about the tissue's mean edge) are
// averaged; twice, the next placement on the plane of the last average (three placements).
// `normals` (e.g. the vertex normals of the prepared mesh) give the first plane. An isotropic
// Gaussian cannot stand for it: a 40 x 12 mm face rests on the crowns of 40 mm of gyri along its
// array and of 12 mm across, and above a sulcus its closest points are the crowns either side, not
// the sulcus floor. `tissue` is the exact mesh the probe touches (before subdivision or envelope),
// `mesh`/`chart` the controller's surface whose vertices get the field. Evaluated at one key vertex
// per chart cell of a quarter of the face width and interpolated bilinearly (the average varies on
// the face's scale). Off the RT path: it allocates and runs about cells x 2 x samples closest-point
// queries. A disabled face returns `normals` unchanged.
std::vector<Eigen::Vector3d> faceAveragedOrientationNormals(
    const geometry::TriangleMesh& mesh, const SurfaceChart& chart,
    const std::vector<Eigen::Vector3d>& normals, const SurfaceModel& tissue,
    const FaceFootprint& face);

}  // namespace ius::surface
