#pragma once
// The share of a ChartRegion swept by the probe's footprint: a grid of cell_m cells over the
// region's bounding box in (s1, s2); a cell counts as swept when its centre has been under the
// footprint, as inside the region when its centre is in it.
//
// The footprint is a rectangle centred on the probe: half_width along the probe's lateral
// (array) axis = aperture / 2, half_length along the other (elevation) axis = the face's
// width / 2 (board: ultrasound.probe.aperture_m, plant.tissue.face_width_m). A move from a to b
// at one yaw sweeps the convex hull of the rectangle at a and at b (exact for a straight move);
// addPose() sweeps the hull between consecutive poses, so a trajectory's samples may be far
// apart. With a yaw change between poses the hull of the two rectangles is used (exact to
// second order in the change).
//
// Grid: cell (column i, row j) has its centre at origin + ((i + 0.5), (j + 0.5)) * cell_m, origin
// = the region's bounding box minimum; row 0 = smallest s2, column 0 = smallest s1. Files as
// docs/run-folder.md: coverage.pgm (P5, 0 outside, 128 in the region not swept, 255
// swept, row 0 first) and coverage.json. Not RT (allocates).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "board/board.hpp"
#include "control/scan_plan/chart_region.hpp"

namespace ius::scan_plan {

struct ProbeFootprint {
  double half_width_m = 0.019;   // along the lateral (array) axis: aperture / 2
  double half_length_m = 0.006;  // along the elevation axis: face width / 2
};

// aperture_m / 2 from ultrasound.probe, face_width_m / 2 from plant.tissue (defaults otherwise).
ProbeFootprint footprintFromBoard(const board::Board& board);

class CoverageMap {
 public:
  // Throws ChartRegionError for a bad region, std::invalid_argument naming cell_m when it is not
  // finite and > 0 or the grid would exceed 4096 x 4096 cells.
  CoverageMap(const ChartRegion& region, double cell_m, const ProbeFootprint& footprint = {});

  // The footprint (half sizes) centred at a, moved straight to b, lateral axis at
  // lateral_yaw_rad from the s1 axis.
  void sweep(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double half_width_m,
             double half_length_m, double lateral_yaw_rad);
  // One sample of a trajectory in contact (the constructor's footprint): sweeps from the
  // previous pose of the stroke. endStroke() before a gap (lift-off): nothing is swept across.
  void addPose(double s1, double s2, double lateral_yaw_rad);
  void endStroke() { has_pose_ = false; }

  double coveragePct() const;  // swept cells in the region / cells in the region * 100
  int width() const { return width_; }
  int height() const { return height_; }
  double cellM() const { return cell_m_; }
  const Eigen::Vector2d& origin() const { return origin_; }
  Eigen::Vector2d cellCentre(int column, int row) const;
  bool inside(int column, int row) const { return inside_[index(column, row)] != 0; }
  bool swept(int column, int row) const { return swept_[index(column, row)] != 0; }
  std::size_t cellsInside() const { return cells_inside_; }
  const ChartRegion& region() const { return region_; }

  // 0 outside, 128 in the region not swept, 255 swept; row 0 (smallest s2) first.
  std::vector<std::uint8_t> image() const;
  // Throw std::runtime_error naming the path when it cannot be written.
  void writePgm(const std::string& path) const;
  std::string json() const;  // {"region", "origin", "spacing_m", "width", "height", "coverage_pct"}
  void writeJson(const std::string& path) const;

 private:
  std::size_t index(int column, int row) const {
    return static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
           static_cast<std::size_t>(column);
  }
  void markConvex(const std::vector<Eigen::Vector2d>& hull);

  ChartRegion region_;
  double cell_m_;
  ProbeFootprint footprint_;
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  int width_ = 0, height_ = 0;
  std::vector<std::uint8_t> inside_, swept_;
  std::size_t cells_inside_ = 0;
  bool has_pose_ = false;
  Eigen::Vector3d anchor_ = Eigen::Vector3d::Zero();  // the stroke's last swept pose (s1, s2, yaw)
};

}  // namespace ius::scan_plan
