#pragma once
// The brain-like dome: the project's shared ground-truth phantom surface (the controller's test
// surface, the simulator's contact surface, perception's reference).
//
// Coordinates (metres, the dome's own frame; place it in the robot base frame with a transform):
//   - z up; the dome stands on the plane z = 0 and is open at the bottom (no floor triangles);
//   - the footprint is the ellipse (x / (length/2))^2 + (y / (width/2))^2 <= 1, centred at the
//     origin, long axis along x;
//   - the base shape is the cap of an ellipsoid cut by z = 0, with its top at (0, 0, height);
//   - gyri and sulci are a height offset: folds of wavelength gyrus_wavelength whose phase is
//     warped by smooth seeded noise, with rounded gyri crowns and sulci sulcus_depth deep; they
//     fade out over the outer rim_taper of the footprint so the rim stays on z = 0.
// The surface is a height field z = height(x, y), so it never overhangs and a point's side
// (above/below) is simply z versus height(x, y). Everything is deterministic for a seed.
#include <array>
#include <cstdint>

#include "geometry/triangle_mesh.hpp"

namespace ius::geometry {

struct BrainDomeParams {
  double length = 0.16;  // m, footprint extent along x
  double width = 0.13;   // m, footprint extent along y
  double height = 0.06;  // m, top of the dome above z = 0
  // Where the ellipsoid is cut, as a fraction of its vertical semi-axis below its centre:
  // 0 is a half-ellipsoid (vertical wall at the rim); larger values give a flatter rim.
  double cap_cut = 0.3;
  double sulcus_depth = 0.003;      // m, crown-to-fundus depth of the folds (0: smooth dome)
  double gyrus_wavelength = 0.022;  // m, distance between neighbouring sulci
  double fold_warp = 2.0;           // rad, amplitude of the noise that meanders the folds
  double rim_taper = 0.15;          // fraction of the footprint radius where the folds fade out
  int rings = 40;                   // mesh resolution: 6 rings^2 triangles (129 -> ~100k)
  std::uint64_t seed = 1;
};

class BrainDome {
 public:
  explicit BrainDome(const BrainDomeParams& params = {});

  const BrainDomeParams& params() const { return params_; }
  // Normalised footprint radius: 0 at the centre, 1 on the rim.
  double footprintRadius(double x, double y) const;
  // Smooth ellipsoidal cap without folds; NaN outside the footprint.
  double baseHeight(double x, double y) const;
  // The fold offset (<= 0) at (x, y), including the rim taper.
  double foldOffset(double x, double y) const;
  // The surface: baseHeight + foldOffset; NaN outside the footprint.
  double height(double x, double y) const;
  // The highest level point (normal within 2.6 deg of vertical) within `radius` of the centre:
  // a gyrus crown, where a probe coming from above lands on the point below it and not on a
  // sulcus wall. The centre's point when none is level.
  Eigen::Vector3d levelCrown(double radius = 0.012) const;
  // The triangle mesh sampling height() on the ring layout (triangles counter-clockwise from
  // above, so normals point out of the tissue).
  TriangleMesh mesh() const;

 private:
  struct Wave {
    double kx = 0, ky = 0, amplitude = 0, phase = 0;
  };
  struct FoldFamily {
    double dx = 1, dy = 0, weight = 0, phase = 0;
    std::array<Wave, 3> warp{};
  };
  BrainDomeParams params_;
  std::array<FoldFamily, 2> families_{};
};

// Convenience: BrainDome(params).mesh().
TriangleMesh makeBrainDome(const BrainDomeParams& params = {});

}  // namespace ius::geometry
