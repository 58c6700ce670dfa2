#pragma once
// Scan patterns over a ChartRegion in surface coordinates (s1, s2): the waypoints the probe
// centre follows in contact, joined by straight segments, with the probe held normal to the
// surface and its lateral (array) axis across the lines.
//
//   line spacing s = aperture * (1 - overlap)
//   planRaster:   parallel lines at exactly s over the region's bounding box in the frame of
//                 spec.direction_rad (the band of lines centred on it), boustrophedon, straight
//                 transitions along the box's sides. Waypoints may leave the region (not |s| <=
//                 0.3: that throws).
//   planCoverage: the lines along the region's longest width (the direction across which it is
//                 narrowest: fewest lines), n = ceil(width / s) of them, the first and last half
//                 a spacing in from the edges (so the footprint reaches them) and evenly spread
//                 in between (actual spacing <= s). Each line is the polygon's intersection
//                 interval(s) at that offset; a non-convex region is split into cells with one
//                 interval per line, each covered boustrophedon. Transitions that would leave the
//                 region follow its boundary. Every waypoint is in the region.
// margin_m keeps the lines that far in from the edges (across) and their ends that far in from
// the boundary (along). Bad input throws PatternSpecError naming the field and the value. Not RT.
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "board/board.hpp"
#include "control/scan_plan/chart_region.hpp"

namespace ius::scan_plan {

struct PatternSpecError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct PatternSpec {
  double aperture_m = 0.038;   // footprint width across the line (ultrasound.probe.aperture_m)
  double overlap = 0.2;        // 0..0.9: share of the aperture neighbouring sweeps share
  double speed_m_s = 0.01;     // along the pattern
  double direction_rad = 0.0;  // raster only: of the lines in the (s1, s2) plane
  double margin_m = 0.0;
};

// aperture from the board's ultrasound probe (the PatternSpec default without one).
PatternSpec patternSpecFromBoard(const board::Board& board);

struct ScanPattern {
  std::vector<Eigen::Vector2d> waypoints;  // (s1, s2) m, in order
  double speed_m_s = 0.0;
  double line_spacing_m = 0.0;  // between neighbouring lines as planned (coverage: <= s)
  int lines = 0;                // sweeps (line intervals) in the pattern
  double length_m = 0.0;        // of the waypoint polyline
  double direction_rad = 0.0;   // of the lines; the probe's lateral axis is at +pi/2 from it
};

double lineSpacing(const PatternSpec& spec);  // validates spec
void validate(const PatternSpec& spec);       // throws PatternSpecError
// The line direction with the fewest lines: along the edge of the convex hull across which the
// region is narrowest, in [0, pi). *width_m: the region's extent across it.
double longestWidthDirection(const ChartRegion& region, double* width_m = nullptr);

ScanPattern planRaster(const ChartRegion& region, const PatternSpec& spec);
ScanPattern planCoverage(const ChartRegion& region, const PatternSpec& spec);
// The same with the lines at direction_rad (spec.direction_rad ignored): e.g. across the probe's
// lateral axis as it is, since `path` keeps the psi the probe has.
ScanPattern planCoverage(const ChartRegion& region, const PatternSpec& spec, double direction_rad);

// The controller's psi (R_d = F Rx(pi) Rz(psi)) puts the probe's lateral (tcp x) axis at chart
// angle -psi. The psi in (-pi, pi] with the lateral axis across lines at direction_rad, and
// the line direction in [0, pi) across the lateral axis of a probe at psi.
double psiAcrossLines(double direction_rad);
double lineDirectionForPsi(double psi_rad);

// The pattern as `path speed s1 s2 ...` command lines (docs/command-protocol.md), at most
// `max_points` points each (<= 24, every line < 512 bytes), coordinates to 1 um.
std::vector<std::string> pathCommandLines(const ScanPattern& pattern, std::size_t max_points = 24);

}  // namespace ius::scan_plan
