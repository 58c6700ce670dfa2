#include "control/scan_plan/scan_pattern.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include "control/scan_plan/planar_geometry.hpp"

namespace ius::scan_plan {
namespace {

using Vector2 = Eigen::Vector2d;

// The pattern's frame: a = along the lines, c = across (to the left).
struct Frame {
  Vector2 along, across;
  explicit Frame(double direction)
      : along(std::cos(direction), std::sin(direction)), across(-along.y(), along.x()) {}
  Vector2 local(const Vector2& p) const { return Vector2(p.dot(along), p.dot(across)); }
  Vector2 chart(double a, double c) const { return a * along + c * across; }
};

struct Interval {
  double a0 = 0.0, a1 = 0.0;
};

// The polygon's intersection with the line c = t, as sorted intervals of a (even-odd rule,
// half-open at vertices so a vertex on the line is counted once).
std::vector<Interval> intervalsAt(const std::vector<Vector2>& local, double t) {
  std::vector<double> crossings;
  const std::size_t n = local.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2& p = local[i];
    const Vector2& q = local[(i + 1) % n];
    if ((p.y() <= t) != (q.y() <= t)) {
      crossings.push_back(p.x() + (t - p.y()) * (q.x() - p.x()) / (q.y() - p.y()));
    }
  }
  std::sort(crossings.begin(), crossings.end());
  std::vector<Interval> intervals;
  for (std::size_t i = 0; i + 1 < crossings.size(); i += 2) {
    if (crossings[i + 1] > crossings[i]) intervals.push_back({crossings[i], crossings[i + 1]});
  }
  return intervals;
}

double polylineLength(const std::vector<Vector2>& points) {
  double length = 0.0;
  for (std::size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

void append(std::vector<Vector2>& points, const Vector2& p) {
  if (points.empty() || (points.back() - p).norm() > 1e-12) points.push_back(p);
}

// Both sides of a strictly: the segments cross at an interior point of each.
bool properlyCross(const Vector2& a, const Vector2& b, const Vector2& c, const Vector2& d) {
  const double scale = 1e-12 * (b - a).norm() * (d - c).norm();
  const double o1 = cross(b - a, c - a), o2 = cross(b - a, d - a);
  const double o3 = cross(d - c, a - c), o4 = cross(d - c, b - c);
  return ((o1 > scale && o2 < -scale) || (o1 < -scale && o2 > scale)) &&
         ((o3 > scale && o4 < -scale) || (o3 < -scale && o4 > scale));
}

// No crossing of the boundary, and samples along it in the region (a segment along an edge or
// through a vertex crosses nothing yet may leave a concave region: the samples catch that).
bool segmentInside(const ChartRegion& region, const Vector2& a, const Vector2& b) {
  const std::size_t n = region.polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (properlyCross(a, b, region.polygon[i], region.polygon[(i + 1) % n])) return false;
  }
  constexpr int kSamples = 64;
  for (int k = 0; k <= kSamples; ++k) {
    if (!region.contains(a + (static_cast<double>(k) / kSamples) * (b - a))) return false;
  }
  return true;
}

// From `from` (the last point appended) to `to`: straight if that stays in the region, else
// onto the boundary and along it the shorter way round.
void connect(const ChartRegion& region, std::vector<Vector2>& points, const Vector2& from,
             const Vector2& to) {
  if (segmentInside(region, from, to)) {
    append(points, to);
    return;
  }
  double arc_from = 0.0, arc_to = 0.0;
  const Vector2 on_from = region.closestBoundaryPoint(from, &arc_from);
  const Vector2 on_to = region.closestBoundaryPoint(to, &arc_to);
  append(points, on_from);
  const double perimeter = region.perimeter();
  double forward = arc_to - arc_from;
  if (forward < 0.0) forward += perimeter;
  const bool go_forward = forward <= perimeter - forward;
  const double travel = go_forward ? forward : perimeter - forward;
  // The vertices passed on the way, in order of arc length from arc_from.
  std::vector<std::pair<double, Vector2>> passed;
  double arc = 0.0;
  for (std::size_t i = 0; i < region.polygon.size(); ++i) {
    double offset = go_forward ? arc - arc_from : arc_from - arc;
    offset = std::fmod(offset, perimeter);
    if (offset < 0.0) offset += perimeter;
    if (offset > 1e-12 && offset < travel - 1e-12) passed.emplace_back(offset, region.polygon[i]);
    arc += (region.polygon[(i + 1) % region.polygon.size()] - region.polygon[i]).norm();
  }
  std::sort(passed.begin(), passed.end(),
            [](const auto& x, const auto& y) { return x.first < y.first; });
  for (const auto& [offset, vertex] : passed) append(points, vertex);
  append(points, on_to);
  append(points, to);
}

struct Sweep {
  double offset = 0.0;
  Interval interval;
};

// The (actual) line offsets across: n = ceil(width / s), the outer ones s/2 inside the band.
std::vector<double> coverageOffsets(double lo, double hi, double spacing, double* actual) {
  const double width = hi - lo;
  const int n = std::max(1, static_cast<int>(std::ceil(width / spacing - 1e-9)));
  std::vector<double> offsets;
  if (n == 1) {
    offsets.push_back(0.5 * (lo + hi));
    *actual = spacing;
    return offsets;
  }
  *actual = (width - spacing) / (n - 1);
  for (int k = 0; k < n; ++k) offsets.push_back(lo + 0.5 * spacing + k * *actual);
  return offsets;
}

void finish(ScanPattern& pattern) {
  for (std::size_t i = 0; i < pattern.waypoints.size(); ++i) {
    const Vector2& p = pattern.waypoints[i];
    for (int axis = 0; axis < 2; ++axis) {
      if (!(std::abs(p[axis]) <= kChartExtentMaxM)) {
        throw PatternSpecError("scan pattern: waypoint " + std::to_string(i) +
                               (axis == 0 ? " s1" : " s2") + " = " + formatNumber(p[axis]) +
                               " is outside [-0.3, 0.3] m: move the region in or turn the lines");
      }
    }
  }
  pattern.length_m = polylineLength(pattern.waypoints);
}

}  // namespace

PatternSpec patternSpecFromBoard(const board::Board& board) {
  PatternSpec spec;
  if (board.ultrasound) spec.aperture_m = board.ultrasound->probe.aperture_m;
  return spec;
}

void validate(const PatternSpec& spec) {
  const auto fail = [](const std::string& field, double value, const std::string& why) {
    throw PatternSpecError("scan pattern: " + field + " = " + formatNumber(value) + " " + why);
  };
  if (!std::isfinite(spec.aperture_m) || !(spec.aperture_m > 0.0)) {
    fail("aperture_m", spec.aperture_m, "must be finite and > 0 m");
  }
  if (!(spec.overlap >= 0.0 && spec.overlap <= 0.9))
    fail("overlap", spec.overlap, "is outside [0, 0.9]");
  if (!std::isfinite(spec.speed_m_s) || !(spec.speed_m_s > 0.0)) {
    fail("speed_m_s", spec.speed_m_s, "must be finite and > 0 m/s");
  }
  if (!std::isfinite(spec.direction_rad))
    fail("direction_rad", spec.direction_rad, "is not finite");
  if (!std::isfinite(spec.margin_m) || !(spec.margin_m >= 0.0)) {
    fail("margin_m", spec.margin_m, "must be finite and >= 0 m");
  }
}

double lineSpacing(const PatternSpec& spec) {
  validate(spec);
  return spec.aperture_m * (1.0 - spec.overlap);
}

double longestWidthDirection(const ChartRegion& region, double* width_m) {
  const std::vector<Vector2> hull = convexHull(region.polygon);
  double best_width = std::numeric_limits<double>::infinity();
  double best_direction = 0.0;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vector2 edge = hull[(i + 1) % hull.size()] - hull[i];
    double direction = std::atan2(edge.y(), edge.x());
    if (direction < 0.0) direction += M_PI;
    if (direction >= M_PI - 1e-12) direction = 0.0;
    const Frame frame(direction);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const Vector2& v : hull) {
      lo = std::min(lo, frame.local(v).y());
      hi = std::max(hi, frame.local(v).y());
    }
    // Ties (a square, a regular hexagon) go to the smaller angle: deterministic.
    const double width = hi - lo;
    if (width < best_width - 1e-12 ||
        (width <= best_width + 1e-12 && direction < best_direction - 1e-12)) {
      best_width = std::min(best_width, width);
      best_direction = direction;
    }
  }
  if (width_m) *width_m = best_width;
  return best_direction;
}

ScanPattern planRaster(const ChartRegion& region, const PatternSpec& spec) {
  const double spacing = lineSpacing(spec);
  region.validate();
  const Frame frame(spec.direction_rad);
  double a_lo = std::numeric_limits<double>::infinity(), a_hi = -a_lo, c_lo = a_lo, c_hi = -a_lo;
  for (const Vector2& v : region.polygon) {
    const Vector2 l = frame.local(v);
    a_lo = std::min(a_lo, l.x());
    a_hi = std::max(a_hi, l.x());
    c_lo = std::min(c_lo, l.y());
    c_hi = std::max(c_hi, l.y());
  }
  a_lo += spec.margin_m;
  a_hi -= spec.margin_m;
  c_lo += spec.margin_m;
  c_hi -= spec.margin_m;
  if (!(a_hi > a_lo) || !(c_hi >= c_lo)) {
    throw PatternSpecError("scan pattern: margin_m = " + formatNumber(spec.margin_m) +
                           " leaves nothing of the region's bounding box");
  }
  const int n = std::max(1, static_cast<int>(std::ceil((c_hi - c_lo) / spacing - 1e-9)));
  const double first = 0.5 * (c_lo + c_hi) - 0.5 * (n - 1) * spacing;  // band centred
  ScanPattern pattern;
  pattern.speed_m_s = spec.speed_m_s;
  pattern.line_spacing_m = spacing;
  pattern.direction_rad = spec.direction_rad;
  pattern.lines = n;
  for (int k = 0; k < n; ++k) {
    const double c = first + k * spacing;
    const bool forward = k % 2 == 0;
    append(pattern.waypoints, frame.chart(forward ? a_lo : a_hi, c));
    append(pattern.waypoints, frame.chart(forward ? a_hi : a_lo, c));
  }
  finish(pattern);
  return pattern;
}

ScanPattern planCoverage(const ChartRegion& region, const PatternSpec& spec) {
  region.validate();
  return planCoverage(region, spec, longestWidthDirection(region));
}

double psiAcrossLines(double direction_rad) {
  return -std::remainder(direction_rad + M_PI / 2.0, 2.0 * M_PI);
}

double lineDirectionForPsi(double psi_rad) {
  double direction = std::fmod(-psi_rad - M_PI / 2.0, M_PI);
  if (direction < 0.0) direction += M_PI;
  return direction >= M_PI - 1e-12 ? 0.0 : direction;  // lines have no sense: pi is 0
}

ScanPattern planCoverage(const ChartRegion& region, const PatternSpec& spec, double direction) {
  const double spacing = lineSpacing(spec);
  region.validate();
  if (!std::isfinite(direction)) {
    throw PatternSpecError("scan pattern: direction_rad = " + formatNumber(direction) +
                           " is not finite");
  }
  const Frame frame(direction);
  std::vector<Vector2> local;
  double c_lo = std::numeric_limits<double>::infinity(), c_hi = -c_lo;
  for (const Vector2& v : region.polygon) {
    local.push_back(frame.local(v));
    c_lo = std::min(c_lo, local.back().y());
    c_hi = std::max(c_hi, local.back().y());
  }
  c_lo += spec.margin_m;
  c_hi -= spec.margin_m;
  if (!(c_hi > c_lo)) {
    throw PatternSpecError("scan pattern: margin_m = " + formatNumber(spec.margin_m) +
                           " leaves nothing of the region across the lines");
  }
  double actual = spacing;
  const std::vector<double> offsets = coverageOffsets(c_lo, c_hi, spacing, &actual);

  // Cells: runs of lines whose single intervals overlap one to one (a boustrophedon
  // decomposition); a split or a merge of the region starts new cells.
  std::vector<std::vector<Sweep>> cells;
  std::vector<std::pair<int, Interval>> open;  // cell index, its last interval
  for (double t : offsets) {
    std::vector<Interval> intervals = intervalsAt(local, t);
    for (Interval& interval : intervals) {
      interval.a0 += spec.margin_m;
      interval.a1 -= spec.margin_m;
    }
    intervals.erase(std::remove_if(intervals.begin(), intervals.end(),
                                   [](const Interval& i) { return !(i.a1 >= i.a0); }),
                    intervals.end());
    const auto overlaps = [](const Interval& x, const Interval& y) {
      return std::max(x.a0, y.a0) <= std::min(x.a1, y.a1);
    };
    std::vector<std::pair<int, Interval>> next;
    for (const Interval& interval : intervals) {
      int match = -1, matches = 0;
      for (std::size_t j = 0; j < open.size(); ++j) {
        if (overlaps(open[j].second, interval)) {
          match = static_cast<int>(j);
          ++matches;
        }
      }
      bool one_to_one = matches == 1;
      if (one_to_one) {
        for (const Interval& other : intervals) {
          if (&other != &interval && overlaps(open[match].second, other)) one_to_one = false;
        }
      }
      int cell = 0;
      if (one_to_one) {
        cell = open[match].first;
      } else {
        cell = static_cast<int>(cells.size());
        cells.emplace_back();
      }
      cells[cell].push_back({t, interval});
      next.emplace_back(cell, interval);
    }
    open = std::move(next);
  }

  ScanPattern pattern;
  pattern.speed_m_s = spec.speed_m_s;
  pattern.line_spacing_m = actual;
  pattern.direction_rad = direction;
  std::vector<bool> done(cells.size(), false);
  for (std::size_t visited = 0; visited < cells.size(); ++visited) {
    // The next cell: the one with a start (first or last line, either end) nearest to here.
    double best = std::numeric_limits<double>::infinity();
    std::size_t best_cell = 0;
    bool reversed = false, from_high = false;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      if (done[c]) continue;
      for (int option = 0; option < 4; ++option) {
        const Sweep& sweep = option < 2 ? cells[c].front() : cells[c].back();
        const double a = option % 2 == 0 ? sweep.interval.a0 : sweep.interval.a1;
        const Vector2 start = frame.chart(a, sweep.offset);
        const double distance = pattern.waypoints.empty()
                                    ? (option == 0 ? 0.0 : 1.0)
                                    : (start - pattern.waypoints.back()).norm();
        if (distance < best - 1e-12) {
          best = distance;
          best_cell = c;
          reversed = option >= 2;
          from_high = option % 2 == 1;
        }
      }
    }
    done[best_cell] = true;
    std::vector<Sweep> sweeps = cells[best_cell];
    if (reversed) std::reverse(sweeps.begin(), sweeps.end());
    bool high = from_high;
    for (const Sweep& sweep : sweeps) {
      const Vector2 start = frame.chart(high ? sweep.interval.a1 : sweep.interval.a0, sweep.offset);
      const Vector2 end = frame.chart(high ? sweep.interval.a0 : sweep.interval.a1, sweep.offset);
      if (pattern.waypoints.empty()) {
        append(pattern.waypoints, start);
      } else {
        connect(region, pattern.waypoints, pattern.waypoints.back(), start);
      }
      append(pattern.waypoints, end);
      ++pattern.lines;
      high = !high;
    }
  }
  finish(pattern);
  return pattern;
}

std::vector<std::string> pathCommandLines(const ScanPattern& pattern, std::size_t max_points) {
  if (max_points < 1 || max_points > 24) {
    throw PatternSpecError("path commands: max_points = " + std::to_string(max_points) +
                           " is outside [1, 24]");
  }
  std::vector<std::string> lines;
  char text[48];
  for (std::size_t i = 0; i < pattern.waypoints.size(); i += max_points) {
    std::snprintf(text, sizeof text, "path %.6f", pattern.speed_m_s);
    std::string line = text;
    for (std::size_t k = i; k < std::min(pattern.waypoints.size(), i + max_points); ++k) {
      std::snprintf(text, sizeof text, " %.6f %.6f", pattern.waypoints[k].x(),
                    pattern.waypoints[k].y());
      line += text;
    }
    lines.push_back(line);
  }
  return lines;
}

}  // namespace ius::scan_plan
