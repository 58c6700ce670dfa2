#include "geometry/brain_dome.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include "geometry/ring_disk.hpp"

namespace ius::geometry {

namespace {
// std::mt19937_64's output sequence is fixed by the standard; the distributions are not, so the
// conversion to [0, 1) is done here to keep the dome identical on every platform.
double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

double smoothstep(double edge0, double edge1, double x) {
  const double t = std::clamp((x - edge0) / (edge1 - edge0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
}  // namespace

BrainDome::BrainDome(const BrainDomeParams& params) : params_(params) {
  std::mt19937_64 rng(params.seed);
  const double k = 2.0 * std::numbers::pi / params.gyrus_wavelength;
  const double main_angle = std::numbers::pi * uniform01(rng);
  // The second family crosses the first at 60-120 degrees and is weaker, so folds branch.
  const double cross_angle = main_angle + std::numbers::pi * (1.0 / 3.0 + uniform01(rng) / 3.0);
  const double angles[2] = {main_angle, cross_angle};
  const double weights[2] = {0.75, 0.25};
  for (int f = 0; f < 2; ++f) {
    FoldFamily& family = families_[static_cast<std::size_t>(f)];
    family.dx = std::cos(angles[f]);
    family.dy = std::sin(angles[f]);
    family.weight = weights[f];
    family.phase = 2.0 * std::numbers::pi * uniform01(rng);
    for (Wave& wave : family.warp) {
      // Warp wavelengths of 3-5 fold wavelengths: the folds meander, they do not crinkle.
      const double warp_k = k * (0.2 + 0.13 * uniform01(rng));
      const double warp_angle = 2.0 * std::numbers::pi * uniform01(rng);
      wave.kx = warp_k * std::cos(warp_angle);
      wave.ky = warp_k * std::sin(warp_angle);
      wave.amplitude = params.fold_warp / 3.0 * (0.6 + 0.8 * uniform01(rng));
      wave.phase = 2.0 * std::numbers::pi * uniform01(rng);
    }
  }
}

double BrainDome::footprintRadius(double x, double y) const {
  const double a = 0.5 * params_.length;
  const double b = 0.5 * params_.width;
  return std::sqrt((x / a) * (x / a) + (y / b) * (y / b));
}

double BrainDome::baseHeight(double x, double y) const {
  const double rho = footprintRadius(x, y);
  if (!(rho <= 1.0)) return std::numeric_limits<double>::quiet_NaN();
  const double u = params_.cap_cut;
  const double c = params_.height / (1.0 - u);  // vertical semi-axis of the ellipsoid
  return c * (std::sqrt(std::max(0.0, 1.0 - rho * rho * (1.0 - u * u))) - u);
}

double BrainDome::foldOffset(double x, double y) const {
  if (params_.sulcus_depth == 0.0) return 0.0;
  const double k = 2.0 * std::numbers::pi / params_.gyrus_wavelength;
  double f = 0.0;
  for (const FoldFamily& family : families_) {
    double phase = k * (family.dx * x + family.dy * y) + family.phase;
    for (const Wave& wave : family.warp) {
      phase += wave.amplitude * std::sin(wave.kx * x + wave.ky * y + wave.phase);
    }
    f += family.weight * std::sin(phase);
  }
  // f = 1 on a crown, -1 at a fundus; squaring (1 - f) / 2 gives broad gyri and narrow sulci.
  const double fold = 0.5 * (1.0 - f);
  const double rho = footprintRadius(x, y);
  const double taper = 1.0 - smoothstep(1.0 - params_.rim_taper, 1.0, rho);
  return -params_.sulcus_depth * fold * fold * taper;
}

Eigen::Vector3d BrainDome::levelCrown(double radius) const {
  double best = -1.0;
  Eigen::Vector3d crown(0.0, 0.0, height(0.0, 0.0));
  const double h = 1e-4;
  for (double x = -radius; x <= radius; x += 0.0005) {
    for (double y = -radius; y <= radius; y += 0.0005) {
      const double gx = (height(x + h, y) - height(x - h, y)) / (2 * h);
      const double gy = (height(x, y + h) - height(x, y - h)) / (2 * h);
      const double nz = 1.0 / std::sqrt(1.0 + gx * gx + gy * gy);
      const double z = height(x, y);
      if (nz > 0.999 && z > best) {
        best = z;
        crown = Eigen::Vector3d(x, y, z);
      }
    }
  }
  return crown;
}

double BrainDome::height(double x, double y) const {
  return baseHeight(x, y) + foldOffset(x, y);
}

TriangleMesh BrainDome::mesh() const {
  // Rings evenly spaced along the ellipsoid's polar angle, so edges have similar 3D lengths on
  // the steep rim and on the flat top.
  const double polar_max = std::acos(params_.cap_cut);
  TriangleMesh mesh = makeRingDisk(params_.rings, [polar_max](double f) {
    return std::sin(polar_max * f) / std::sin(polar_max);
  });
  const double a = 0.5 * params_.length;
  const double b = 0.5 * params_.width;
  for (auto& v : mesh.vertices) {
    const double x = a * v.x();
    const double y = b * v.y();
    // The rim ring is exactly on rho = 1; clamp rounding so height() stays defined there.
    const double rho = footprintRadius(x, y);
    const double scale = rho > 1.0 ? 1.0 / rho : 1.0;
    v = Eigen::Vector3d(x * scale, y * scale, height(x * scale, y * scale));
  }
  return mesh;
}

TriangleMesh makeBrainDome(const BrainDomeParams& params) {
  return BrainDome(params).mesh();
}

}  // namespace ius::geometry
