#include "control/scan_plan/chart_region.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include "control/scan_plan/planar_geometry.hpp"

namespace ius::scan_plan {
namespace {

using Vector2 = Eigen::Vector2d;

std::string point(const Vector2& p) {
  return "(" + formatNumber(p.x()) + ", " + formatNumber(p.y()) + ")";
}

// Orientation of c relative to a->b: +1 left, -1 right, 0 on the line (relative tolerance).
int orientation(const Vector2& a, const Vector2& b, const Vector2& c) {
  const double value = cross(b - a, c - a);
  const double scale = (b - a).norm() * (c - a).norm();
  if (std::abs(value) <= 1e-12 * scale) return 0;
  return value > 0.0 ? 1 : -1;
}

bool onSegment(const Vector2& a, const Vector2& b, const Vector2& p) {
  return p.x() >= std::min(a.x(), b.x()) - 1e-15 && p.x() <= std::max(a.x(), b.x()) + 1e-15 &&
         p.y() >= std::min(a.y(), b.y()) - 1e-15 && p.y() <= std::max(a.y(), b.y()) + 1e-15;
}

// Closed segments ab and cd share a point.
bool segmentsTouch(const Vector2& a, const Vector2& b, const Vector2& c, const Vector2& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 != o2 && o3 != o4 && o1 != 0 && o2 != 0 && o3 != 0 && o4 != 0) return true;
  return (o1 == 0 && onSegment(a, b, c)) || (o2 == 0 && onSegment(a, b, d)) ||
         (o3 == 0 && onSegment(c, d, a)) || (o4 == 0 && onSegment(c, d, b));
}

Vector2 closestOnSegment(const Vector2& a, const Vector2& b, const Vector2& p, double* t_out) {
  const Vector2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0.0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  if (t_out) *t_out = t;
  return a + t * ab;
}

double parseNumber(std::string_view text, std::string_view whole, const std::string& field) {
  const std::string word(text);
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(word.c_str(), &end);
  if (word.empty() || end == word.c_str() || *end != '\0' || errno == ERANGE ||
      !std::isfinite(value)) {
    throw ChartRegionError("region '" + std::string(whole) + "': " + field + " = '" + word +
                           "' is not a finite number");
  }
  return value;
}

std::vector<std::string_view> split(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t at = text.find(separator, start);
    parts.push_back(
        text.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

std::string_view trim(std::string_view text) {
  while (!text.empty() && (text.front() == ' ' || text.front() == '\t')) text.remove_prefix(1);
  while (!text.empty() && (text.back() == ' ' || text.back() == '\t')) text.remove_suffix(1);
  return text;
}

}  // namespace

ChartRegion ChartRegion::rectangle(double s1_min, double s2_min, double s1_max, double s2_max) {
  if (!(s1_max > s1_min)) {
    throw ChartRegionError("region: s1_max = " + formatNumber(s1_max) +
                           " must be > s1_min = " + formatNumber(s1_min));
  }
  if (!(s2_max > s2_min)) {
    throw ChartRegionError("region: s2_max = " + formatNumber(s2_max) +
                           " must be > s2_min = " + formatNumber(s2_min));
  }
  return fromPolygon({Vector2(s1_min, s2_min), Vector2(s1_max, s2_min), Vector2(s1_max, s2_max),
                      Vector2(s1_min, s2_max)});
}

ChartRegion ChartRegion::fromPolygon(std::vector<Eigen::Vector2d> vertices) {
  ChartRegion region;
  region.polygon = std::move(vertices);
  region.validate();
  return region;
}

void ChartRegion::validate() const {
  const std::size_t n = polygon.size();
  if (n < 3) {
    throw ChartRegionError("region: vertices = " + std::to_string(n) + ", expected at least 3");
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int axis = 0; axis < 2; ++axis) {
      const double value = polygon[i][axis];
      const std::string field =
          "region: vertex " + std::to_string(i) + (axis == 0 ? " s1" : " s2") + " = ";
      if (!std::isfinite(value))
        throw ChartRegionError(field + formatNumber(value) + " is not finite");
      if (std::abs(value) > kChartExtentMaxM) {
        throw ChartRegionError(field + formatNumber(value) + " is outside [" +
                               formatNumber(-kChartExtentMaxM) + ", " +
                               formatNumber(kChartExtentMaxM) + "] m");
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2& a = polygon[i];
    const Vector2& b = polygon[(i + 1) % n];
    if ((b - a).norm() <= kBoundaryTolerance) {
      throw ChartRegionError("region: vertex " + std::to_string((i + 1) % n) + " = " + point(b) +
                             " repeats vertex " + std::to_string(i));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    const Vector2& a = polygon[i];
    const Vector2& b = polygon[(i + 1) % n];
    // The next edge must not fold back over this one.
    const Vector2& c = polygon[(i + 2) % n];
    if (orientation(a, b, c) == 0 && (b - a).dot(c - b) < 0.0) {
      throw ChartRegionError("region: vertex " + std::to_string((i + 1) % n) + " = " + point(b) +
                             ": the boundary folds back on itself (not a simple polygon)");
    }
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through vertex 0
      const Vector2& d = polygon[j];
      const Vector2& e = polygon[(j + 1) % n];
      if (segmentsTouch(a, b, d, e)) {
        throw ChartRegionError("region: edge " + std::to_string(i) + "-" +
                               std::to_string((i + 1) % n) + " " + point(a) + "-" + point(b) +
                               " meets edge " + std::to_string(j) + "-" +
                               std::to_string((j + 1) % n) + " " + point(d) + "-" + point(e) +
                               ": the polygon is not simple");
      }
    }
  }
  const double a = area();
  if (!(a > 1e-12)) {
    throw ChartRegionError("region: area = " + formatNumber(a) + " m^2, expected > 0");
  }
}

double ChartRegion::area() const {
  double twice = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    twice += cross(polygon[i], polygon[(i + 1) % polygon.size()]);
  }
  return std::abs(0.5 * twice);
}

bool ChartRegion::contains(const Eigen::Vector2d& p) const {
  const std::size_t n = polygon.size();
  bool inside = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vector2& a = polygon[i];
    const Vector2& b = polygon[j];
    if ((closestOnSegment(a, b, p, nullptr) - p).norm() <= kBoundaryTolerance) return true;
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const double x = a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y());
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

ChartBounds ChartRegion::bounds() const {
  ChartBounds box;
  box.min = Vector2::Constant(std::numeric_limits<double>::infinity());
  box.max = -box.min;
  for (const Vector2& v : polygon) {
    box.min = box.min.cwiseMin(v);
    box.max = box.max.cwiseMax(v);
  }
  return box;
}

double ChartRegion::perimeter() const {
  double length = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    length += (polygon[(i + 1) % polygon.size()] - polygon[i]).norm();
  }
  return length;
}

Eigen::Vector2d ChartRegion::closestBoundaryPoint(const Eigen::Vector2d& p, double* arc_m) const {
  double best = std::numeric_limits<double>::infinity();
  Vector2 closest = polygon.front();
  double arc = 0.0, best_arc = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2& a = polygon[i];
    const Vector2& b = polygon[(i + 1) % polygon.size()];
    double t = 0.0;
    const Vector2 q = closestOnSegment(a, b, p, &t);
    const double distance = (q - p).norm();
    if (distance < best) {
      best = distance;
      closest = q;
      best_arc = arc + t * (b - a).norm();
    }
    arc += (b - a).norm();
  }
  if (arc_m) *arc_m = best_arc;
  return closest;
}

Eigen::Vector2d ChartRegion::boundaryPointAt(double arc_m) const {
  const double total = perimeter();
  double arc = std::fmod(arc_m, total);
  if (arc < 0.0) arc += total;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vector2& a = polygon[i];
    const Vector2& b = polygon[(i + 1) % polygon.size()];
    const double length = (b - a).norm();
    if (arc <= length) return a + (arc / length) * (b - a);
    arc -= length;
  }
  return polygon.front();
}

ChartRegion parseChartRegion(std::string_view text) {
  const std::string_view whole = text;
  const std::string_view body = trim(text);
  const auto fail = [&](const std::string& why) -> ChartRegion {
    throw ChartRegionError("region '" + std::string(whole) + "': " + why);
  };
  try {
    if (body.substr(0, 5) == "rect:") {
      const auto parts = split(body.substr(5), ',');
      if (parts.size() != 4) {
        return fail("expected 4 numbers S1MIN,S2MIN,S1MAX,S2MAX (m), got " +
                    std::to_string(parts.size()));
      }
      static const char* kNames[4] = {"s1_min", "s2_min", "s1_max", "s2_max"};
      double v[4];
      for (int i = 0; i < 4; ++i) v[i] = parseNumber(trim(parts[i]), whole, kNames[i]);
      return ChartRegion::rectangle(v[0], v[1], v[2], v[3]);
    }
    if (body.substr(0, 5) == "poly:") {
      const auto points = split(body.substr(5), ';');
      std::vector<Vector2> vertices;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const auto xy = split(points[i], ',');
        if (xy.size() != 2) {
          return fail("vertex " + std::to_string(i) + " = '" + std::string(points[i]) +
                      "': expected S1,S2 (m)");
        }
        const std::string field = "vertex " + std::to_string(i);
        vertices.emplace_back(parseNumber(trim(xy[0]), whole, field + " s1"),
                              parseNumber(trim(xy[1]), whole, field + " s2"));
      }
      return ChartRegion::fromPolygon(std::move(vertices));
    }
  } catch (const ChartRegionError& error) {
    const std::string message = error.what();
    if (message.rfind("region '", 0) == 0) throw;
    // "region: <field> ..." from validation: quote the text it came from.
    return fail(message.substr(std::string("region: ").size()));
  }
  return fail("expected rect:S1MIN,S2MIN,S1MAX,S2MAX or poly:S1,S2;S1,S2;... (m)");
}

std::string regionJson(const ChartRegion& region) {
  std::string json = "[";
  char text[64];
  for (std::size_t i = 0; i < region.polygon.size(); ++i) {
    std::snprintf(text, sizeof text, "%s[%.9g, %.9g]", i ? ", " : "", region.polygon[i].x(),
                  region.polygon[i].y());
    json += text;
  }
  return json + "]";
}

}  // namespace ius::scan_plan
