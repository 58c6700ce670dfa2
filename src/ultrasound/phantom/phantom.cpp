#include "ultrasound/phantom/phantom.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace ius::ultrasound {

namespace {

geometry::BrainDomeParams domeParams(const board::UsPhantom& p) {
  geometry::BrainDomeParams params;
  params.length = p.length_m;
  params.width = p.width_m;
  params.height = p.height_m;
  params.cap_cut = p.cap_cut;
  params.sulcus_depth = p.sulcus_depth_m;
  params.gyrus_wavelength = p.gyrus_wavelength_m;
  params.fold_warp = p.fold_warp;
  params.rim_taper = p.rim_taper;
  params.seed = p.dome_seed;
  return params;
}

Eigen::Isometry3d toIsometry(const board::Offset& offset) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = board::rotationFromRpy(offset.rpy);
  pose.translation() = offset.xyz;
  return pose;
}

}  // namespace

Phantom::Phantom(const board::UsPhantom& description)
    : description_(description),
      base_T_phantom_(toIsometry(description.base_T_phantom)),
      dome_(domeParams(description)) {
  for (const auto& inc : description_.inclusions) {
    Solid solid;
    solid.pose = toIsometry(inc.pose);
    solid.inverse = solid.pose.inverse();
    solid.shape = inc.shape;
    solid.scale = inc.shape == board::UsShape::kEllipsoid
                      ? inc.semi_axes_m
                      : Eigen::Vector3d(inc.radius_m, inc.radius_m, 0.5 * inc.length_m);
    inclusions_.push_back(solid);
  }
  checkCover();
}

Phantom Phantom::fromBoard(const board::Board& board) {
  if (!board.ultrasound || board.ultrasound->phantom_file.empty()) {
    throw std::invalid_argument("board '" + board.name +
                                "': ultrasound.phantom is missing (expected a phantom file)");
  }
  return Phantom(board::loadUsPhantom(board.ultrasound->phantom_file));
}

// Every inclusion inside the tissue with kMinCover to spare: surface points of each solid are
// tested against the top surface and the table.
void Phantom::checkCover() const {
  for (int i = 0; i < inclusionCount(); ++i) {
    const Solid& s = inclusions_[i];
    double worst = std::numeric_limits<double>::infinity();
    const int n = 24;
    for (int a = 0; a <= n; ++a) {
      for (int b = 0; b < 2 * n; ++b) {
        const double polar = std::numbers::pi * a / n;
        const double azimuth = std::numbers::pi * b / n;
        Eigen::Vector3d local;
        if (s.shape == board::UsShape::kEllipsoid) {
          local = Eigen::Vector3d(std::sin(polar) * std::cos(azimuth),
                                  std::sin(polar) * std::sin(azimuth), std::cos(polar));
        } else {  // rim circles along the axis
          local = Eigen::Vector3d(std::cos(azimuth), std::sin(azimuth), -1.0 + 2.0 * a / n);
        }
        const Eigen::Vector3d p = s.pose * local.cwiseProduct(s.scale);
        const double top = surfaceHeight(p.x(), p.y());
        const double cover = std::isnan(top) ? -1.0 : std::min(top - p.z(), p.z());
        worst = std::min(worst, cover);
      }
    }
    if (!(worst >= kMinCover)) {
      std::ostringstream message;
      message << description_.file.string() << ": inclusions[" << i << "] (" << inclusion(i).name
              << ").centre_m: expected at least " << kMinCover * 1e3
              << " mm of tissue around the inclusion (found " << worst * 1e3 << " mm)";
      throw std::invalid_argument(message.str());
    }
  }
}

double Phantom::surfaceHeight(double x, double y) const {
  if (description_.body == board::UsBody::kSlab) return description_.height_m;
  return dome_.height(x, y);
}

Eigen::Vector3d Phantom::surfaceNormal(double x, double y) const {
  if (description_.body == board::UsBody::kSlab) return Eigen::Vector3d::UnitZ();
  const double h = 1e-4;
  const double gx = (dome_.height(x + h, y) - dome_.height(x - h, y)) / (2 * h);
  const double gy = (dome_.height(x, y + h) - dome_.height(x, y - h)) / (2 * h);
  if (!std::isfinite(gx) || !std::isfinite(gy)) return Eigen::Vector3d::UnitZ();
  return Eigen::Vector3d(-gx, -gy, 1.0).normalized();
}

bool Phantom::insideBody(const Eigen::Vector3d& p) const {
  if (p.z() < 0.0) return false;
  const double top = surfaceHeight(p.x(), p.y());
  return p.z() <= top;  // NaN (outside the footprint) compares false
}

bool Phantom::insideInclusion(int i, const Eigen::Vector3d& p) const {
  const Solid& s = inclusions_[i];
  const Eigen::Vector3d q = (s.inverse * p).cwiseQuotient(s.scale);
  if (s.shape == board::UsShape::kEllipsoid) return q.squaredNorm() <= 1.0;
  return q.head<2>().squaredNorm() <= 1.0 && std::abs(q.z()) <= 1.0;
}

int Phantom::inclusionAt(const Eigen::Vector3d& p) const {
  for (int i = 0; i < inclusionCount(); ++i) {
    if (insideInclusion(i, p)) return i;
  }
  return -1;
}

int Phantom::regionAt(const Eigen::Vector3d& p) const {
  if (p.z() < 0.0) return kSupport;
  if (!insideBody(p)) return kOutside;
  const int inc = inclusionAt(p);
  return inc >= 0 ? inc : kBody;
}

const board::UsMaterial* Phantom::material(int region) const {
  if (region >= 0) return &description_.materials[description_.inclusions[region].material];
  if (region == kBody) return &description_.materials[description_.body_material];
  if (region == kSupport) return &description_.materials[description_.support_material];
  return nullptr;
}

double Phantom::inclusionVolume(int i) const {
  const Eigen::Vector3d& s = inclusions_[i].scale;
  if (inclusions_[i].shape == board::UsShape::kEllipsoid)
    return 4.0 / 3.0 * std::numbers::pi * s.prod();
  return std::numbers::pi * s.x() * s.x() * 2.0 * s.z();
}

double Phantom::inclusionLargestExtent(int i) const {
  const Eigen::Vector3d& s = inclusions_[i].scale;
  if (inclusions_[i].shape == board::UsShape::kEllipsoid) return 2.0 * s.maxCoeff();
  return 2.0 * std::hypot(s.x(), s.z());
}

Eigen::AlignedBox3d Phantom::inclusionBounds(int i) const {
  const Solid& s = inclusions_[i];
  const Eigen::Matrix3d& r = s.pose.linear();
  Eigen::Vector3d half;
  if (s.shape == board::UsShape::kEllipsoid) {
    // Support function of an ellipsoid along each world axis.
    for (int k = 0; k < 3; ++k) half[k] = r.row(k).cwiseProduct(s.scale.transpose()).norm();
  } else {
    for (int k = 0; k < 3; ++k) {
      const double axial = std::abs(r(k, 2)) * s.scale.z();
      const double radial = s.scale.x() * std::sqrt(std::max(0.0, 1.0 - r(k, 2) * r(k, 2)));
      half[k] = axial + radial;
    }
  }
  const Eigen::Vector3d c = s.pose.translation();
  return Eigen::AlignedBox3d(c - half, c + half);
}

bool Phantom::intersectInclusion(int i, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                 double& t0, double& t1) const {
  const Solid& s = inclusions_[i];
  // In the solid's unit frame the ray is q(t) = a + t b (t unchanged by the scaling).
  const Eigen::Vector3d a = (s.inverse * o).cwiseQuotient(s.scale);
  const Eigen::Vector3d b = (s.inverse.linear() * d).cwiseQuotient(s.scale);
  auto circle = [](double ax, double ay, double bx, double by, double& lo, double& hi) {
    const double qa = bx * bx + by * by;
    const double qb = 2.0 * (ax * bx + ay * by);
    const double qc = ax * ax + ay * ay - 1.0;
    if (qa < 1e-300) {
      if (qc > 0.0) return false;
      lo = -std::numeric_limits<double>::infinity();
      hi = std::numeric_limits<double>::infinity();
      return true;
    }
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc <= 0.0) return false;
    const double root = std::sqrt(disc);
    lo = (-qb - root) / (2.0 * qa);
    hi = (-qb + root) / (2.0 * qa);
    return true;
  };
  if (s.shape == board::UsShape::kEllipsoid) {
    const double qa = b.squaredNorm();
    const double qb = 2.0 * a.dot(b);
    const double qc = a.squaredNorm() - 1.0;
    const double disc = qb * qb - 4.0 * qa * qc;
    if (disc <= 0.0) return false;
    const double root = std::sqrt(disc);
    t0 = (-qb - root) / (2.0 * qa);
    t1 = (-qb + root) / (2.0 * qa);
    return true;
  }
  double lo = 0, hi = 0;
  if (!circle(a.x(), a.y(), b.x(), b.y(), lo, hi)) return false;
  double zlo = -std::numeric_limits<double>::infinity(), zhi = -zlo;
  if (std::abs(b.z()) > 1e-300) {
    zlo = (-1.0 - a.z()) / b.z();
    zhi = (1.0 - a.z()) / b.z();
    if (zlo > zhi) std::swap(zlo, zhi);
  } else if (std::abs(a.z()) > 1.0) {
    return false;
  }
  t0 = std::max(lo, zlo);
  t1 = std::min(hi, zhi);
  return t0 < t1;
}

Eigen::Vector3d Phantom::inclusionNormal(int i, const Eigen::Vector3d& p) const {
  const Solid& s = inclusions_[i];
  const Eigen::Vector3d q = (s.inverse * p).cwiseQuotient(s.scale);
  Eigen::Vector3d local;
  if (s.shape == board::UsShape::kEllipsoid) {
    local = q.cwiseQuotient(s.scale);  // gradient of |x / s|^2
  } else {
    const double radial = q.head<2>().norm();
    // On a cap when the (normalised) axial coordinate is further out than the radial one.
    if (std::abs(q.z()) > radial) {
      local = Eigen::Vector3d(0, 0, q.z() > 0 ? 1.0 : -1.0);
    } else {
      local = Eigen::Vector3d(q.x(), q.y(), 0.0);
    }
  }
  if (local.squaredNorm() < 1e-300) local = Eigen::Vector3d::UnitZ();
  return (s.pose.linear() * local).normalized();
}

std::vector<std::uint8_t> inclusionMask(const Phantom& phantom, int inclusion,
                                        const VoxelGrid& grid) {
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(grid.size.prod()), 0);
  const Eigen::AlignedBox3d box = phantom.inclusionBounds(inclusion);
  std::size_t index = 0;
  for (int k = 0; k < grid.size.z(); ++k) {
    for (int j = 0; j < grid.size.y(); ++j) {
      for (int i = 0; i < grid.size.x(); ++i, ++index) {
        const Eigen::Vector3d p = grid.phantom_T_grid * (Eigen::Vector3d(i, j, k) * grid.spacing_m);
        if (box.contains(p) && phantom.insideInclusion(inclusion, p)) mask[index] = 1;
      }
    }
  }
  return mask;
}

std::vector<std::int8_t> regionLabels(const Phantom& phantom, const VoxelGrid& grid) {
  std::vector<std::int8_t> labels(static_cast<std::size_t>(grid.size.prod()), 0);
  std::size_t index = 0;
  for (int k = 0; k < grid.size.z(); ++k) {
    for (int j = 0; j < grid.size.y(); ++j) {
      for (int i = 0; i < grid.size.x(); ++i, ++index) {
        const Eigen::Vector3d p = grid.phantom_T_grid * (Eigen::Vector3d(i, j, k) * grid.spacing_m);
        labels[index] = static_cast<std::int8_t>(phantom.regionAt(p));
      }
    }
  }
  return labels;
}

}  // namespace ius::ultrasound
