#include "control/scan_plan/coverage_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include "control/scan_plan/planar_geometry.hpp"

namespace ius::scan_plan {
namespace {

using Vector2 = Eigen::Vector2d;

std::vector<Vector2> rectangleCorners(const Vector2& centre, double half_width, double half_length,
                                      double yaw) {
  const Vector2 lateral(std::cos(yaw), std::sin(yaw));
  const Vector2 elevation(-lateral.y(), lateral.x());
  return {centre + half_width * lateral + half_length * elevation,
          centre - half_width * lateral + half_length * elevation,
          centre - half_width * lateral - half_length * elevation,
          centre + half_width * lateral - half_length * elevation};
}

}  // namespace

ProbeFootprint footprintFromBoard(const board::Board& board) {
  ProbeFootprint footprint;
  if (board.ultrasound) footprint.half_width_m = 0.5 * board.ultrasound->probe.aperture_m;
  footprint.half_length_m =
      0.5 * (board.plant ? board.plant->tissue.face_width_m : board::TissueContact{}.face_width_m);
  return footprint;
}

CoverageMap::CoverageMap(const ChartRegion& region, double cell_m, const ProbeFootprint& footprint)
    : region_(region), cell_m_(cell_m), footprint_(footprint) {
  region_.validate();
  if (!std::isfinite(cell_m) || !(cell_m > 0.0)) {
    throw std::invalid_argument("coverage map: cell_m = " + std::to_string(cell_m) +
                                " must be finite and > 0 m");
  }
  const ChartBounds box = region_.bounds();
  origin_ = box.min;
  const double columns = std::ceil((box.max.x() - box.min.x()) / cell_m - 1e-9);
  const double rows = std::ceil((box.max.y() - box.min.y()) / cell_m - 1e-9);
  if (columns > 4096 || rows > 4096) {
    throw std::invalid_argument("coverage map: cell_m = " + std::to_string(cell_m) + " gives " +
                                std::to_string(columns) + " x " + std::to_string(rows) +
                                " cells, more than 4096 x 4096");
  }
  width_ = std::max(1, static_cast<int>(columns));
  height_ = std::max(1, static_cast<int>(rows));
  inside_.assign(static_cast<std::size_t>(width_) * height_, 0);
  swept_.assign(inside_.size(), 0);
  for (int row = 0; row < height_; ++row) {
    for (int column = 0; column < width_; ++column) {
      if (region_.contains(cellCentre(column, row))) {
        inside_[index(column, row)] = 1;
        ++cells_inside_;
      }
    }
  }
}

Eigen::Vector2d CoverageMap::cellCentre(int column, int row) const {
  return origin_ + cell_m_ * Vector2(column + 0.5, row + 0.5);
}

void CoverageMap::markConvex(const std::vector<Vector2>& hull) {
  Vector2 lo = hull.front(), hi = hull.front();
  for (const Vector2& p : hull) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // Cells whose centres can lie in the hull's box.
  const int c0 = std::max(0, static_cast<int>(std::ceil((lo.x() - origin_.x()) / cell_m_ - 0.5)));
  const int c1 =
      std::min(width_ - 1, static_cast<int>(std::floor((hi.x() - origin_.x()) / cell_m_ - 0.5)));
  const int r0 = std::max(0, static_cast<int>(std::ceil((lo.y() - origin_.y()) / cell_m_ - 0.5)));
  const int r1 =
      std::min(height_ - 1, static_cast<int>(std::floor((hi.y() - origin_.y()) / cell_m_ - 0.5)));
  const std::size_t n = hull.size();
  for (int row = r0; row <= r1; ++row) {
    for (int column = c0; column <= c1; ++column) {
      const Vector2 p = cellCentre(column, row);
      bool in = true;
      for (std::size_t k = 0; k < n && in; ++k) {
        in = cross(hull[(k + 1) % n] - hull[k], p - hull[k]) >= 0.0;
      }
      if (in) swept_[index(column, row)] = 1;
    }
  }
}

void CoverageMap::sweep(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_width_m,
                        double half_length_m, double lateral_yaw_rad) {
  std::vector<Vector2> corners = rectangleCorners(a, half_width_m, half_length_m, lateral_yaw_rad);
  const std::vector<Vector2> at_b =
      rectangleCorners(b, half_width_m, half_length_m, lateral_yaw_rad);
  corners.insert(corners.end(), at_b.begin(), at_b.end());
  markConvex(convexHull(std::move(corners)));
}

void CoverageMap::addPose(double s1, double s2, double lateral_yaw_rad) {
  const Eigen::Vector3d pose(s1, s2, lateral_yaw_rad);
  if (!pose.allFinite()) return;
  if (!has_pose_) {
    has_pose_ = true;
    anchor_ = pose;
    sweep(pose.head<2>(), pose.head<2>(), footprint_.half_width_m, footprint_.half_length_m,
          lateral_yaw_rad);
    return;
  }
  // Sweep once the probe has moved a quarter cell or turned: a 1 kHz trajectory then costs one
  // hull per few samples, and a straight hull over a quarter cell misses nothing.
  const double moved = (pose.head<2>() - anchor_.head<2>()).norm();
  const double turned = std::abs(std::remainder(pose.z() - anchor_.z(), 2.0 * M_PI));
  if (moved < 0.25 * cell_m_ && turned < 0.25 * cell_m_ / footprint_.half_width_m) return;
  std::vector<Vector2> corners = rectangleCorners(anchor_.head<2>(), footprint_.half_width_m,
                                                  footprint_.half_length_m, anchor_.z());
  const std::vector<Vector2> now = rectangleCorners(pose.head<2>(), footprint_.half_width_m,
                                                    footprint_.half_length_m, lateral_yaw_rad);
  corners.insert(corners.end(), now.begin(), now.end());
  markConvex(convexHull(std::move(corners)));
  anchor_ = pose;
}

double CoverageMap::coveragePct() const {
  if (cells_inside_ == 0) return 0.0;
  std::size_t swept = 0;
  for (std::size_t i = 0; i < inside_.size(); ++i) swept += inside_[i] && swept_[i];
  return 100.0 * static_cast<double>(swept) / static_cast<double>(cells_inside_);
}

std::vector<std::uint8_t> CoverageMap::image() const {
  std::vector<std::uint8_t> pixels(inside_.size(), 0);
  for (std::size_t i = 0; i < inside_.size(); ++i) {
    if (inside_[i]) pixels[i] = swept_[i] ? 255 : 128;
  }
  return pixels;
}

void CoverageMap::writePgm(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("coverage map: cannot write " + path);
  out << "P5\n" << width_ << " " << height_ << "\n255\n";
  const std::vector<std::uint8_t> pixels = image();
  out.write(reinterpret_cast<const char*>(pixels.data()),
            static_cast<std::streamsize>(pixels.size()));
  if (!out) throw std::runtime_error("coverage map: cannot write " + path);
}

std::string CoverageMap::json() const {
  char text[256];
  std::snprintf(text, sizeof text,
                ", \"origin\": [%.9g, %.9g], \"spacing_m\": %.9g, \"width\": %d, \"height\": %d, "
                "\"coverage_pct\": %.6g}",
                origin_.x(), origin_.y(), cell_m_, width_, height_, coveragePct());
  return "{\"region\": " + regionJson(region_) + text;
}

void CoverageMap::writeJson(const std::string& path) const {
  std::ofstream out(path);
  if (!out) throw std::runtime_error("coverage map: cannot write " + path);
  out << json() << "\n";
  if (!out) throw std::runtime_error("coverage map: cannot write " + path);
}

}  // namespace ius::scan_plan
