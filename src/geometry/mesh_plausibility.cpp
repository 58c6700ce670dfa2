#include "geometry/mesh_plausibility.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numeric>
#include <vector>

namespace ius::geometry {
namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.4g", value);
  return text;
}

std::string vector(const Eigen::Vector3d& v) {
  return "(" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + ")";
}

std::string percent(double fraction) {
  return number(100.0 * fraction) + "%";
}

std::size_t findRoot(std::vector<std::uint32_t>& parent, std::uint32_t i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

}  // namespace

MeshPlausibilityFigures measurePlausibility(const TriangleMesh& mesh, const Eigen::Vector3d& up_in,
                                            double significant_component_fraction,
                                            double vertical_face_cos) {
  MeshPlausibilityFigures figures;
  const std::size_t m = mesh.triangles.size();
  figures.triangles = m;
  if (m == 0 || mesh.vertices.empty()) return figures;
  const Eigen::Vector3d up = up_in.normalized();

  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    for (int k = 0; k < 3; ++k) box.extend(mesh.vertices[static_cast<std::size_t>(tri[k])]);
  }
  figures.extent_m = box.sizes().maxCoeff();
  figures.centre = box.center();

  // Areas and the orientation figures.
  std::vector<double> areas(m);
  double up_weighted = 0.0, vertical_area = 0.0;
  for (std::size_t t = 0; t < m; ++t) {
    const Eigen::Vector3i& tri = mesh.triangles[t];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Eigen::Vector3d cross = (mesh.vertices[static_cast<std::size_t>(tri[1])] - a)
                                      .cross(mesh.vertices[static_cast<std::size_t>(tri[2])] - a);
    const double double_area = cross.norm();
    areas[t] = 0.5 * double_area;
    figures.area_m2 += areas[t];
    if (double_area > 0.0) {
      const double cos_up = cross.dot(up) / double_area;
      up_weighted += areas[t] * cos_up;
      if (std::abs(cos_up) < vertical_face_cos) vertical_area += areas[t];
    }
  }
  if (figures.area_m2 > 0.0) {
    figures.up_alignment = up_weighted / figures.area_m2;
    figures.vertical_area_fraction = vertical_area / figures.area_m2;
  }

  // Undirected edges by sorting half-edges (key = (min, max) vertex, direction = min -> max).
  struct HalfEdge {
    std::uint64_t key;
    std::uint32_t triangle;
    bool forward;  // runs min -> max
  };
  std::vector<HalfEdge> half_edges;
  half_edges.reserve(3 * m);
  for (std::size_t t = 0; t < m; ++t) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint64_t>(static_cast<std::uint32_t>(mesh.triangles[t][k]));
      const auto b =
          static_cast<std::uint64_t>(static_cast<std::uint32_t>(mesh.triangles[t][(k + 1) % 3]));
      half_edges.push_back(
          {(std::min(a, b) << 32) | std::max(a, b), static_cast<std::uint32_t>(t), a < b});
    }
  }
  std::sort(half_edges.begin(), half_edges.end(),
            [](const HalfEdge& x, const HalfEdge& y) { return x.key < y.key; });

  std::vector<std::uint32_t> parent(m);
  std::iota(parent.begin(), parent.end(), 0u);
  for (std::size_t i = 0; i < half_edges.size();) {
    std::size_t j = i + 1;
    while (j < half_edges.size() && half_edges[j].key == half_edges[i].key) ++j;
    const std::size_t uses = j - i;
    ++figures.edges;
    if (uses == 1) ++figures.boundary_edges;
    if (uses >= 2) ++figures.shared_edges;
    if (uses >= 3) ++figures.non_manifold_edges;
    if (uses == 2 && half_edges[i].forward == half_edges[i + 1].forward) {
      ++figures.inconsistent_edges;
    }
    for (std::size_t k = i + 1; k < j; ++k) {
      const std::size_t ra = findRoot(parent, half_edges[i].triangle);
      const std::size_t rb = findRoot(parent, half_edges[k].triangle);
      if (ra != rb) parent[std::max(ra, rb)] = static_cast<std::uint32_t>(std::min(ra, rb));
    }
    i = j;
  }

  // Component areas (indexed by root).
  std::vector<double> component_area(m, 0.0);
  for (std::size_t t = 0; t < m; ++t)
    component_area[findRoot(parent, static_cast<std::uint32_t>(t))] += areas[t];
  double largest = 0.0;
  for (std::size_t t = 0; t < m; ++t) {
    if (parent[t] != t) continue;
    ++figures.components;
    largest = std::max(largest, component_area[t]);
    if (component_area[t] >= significant_component_fraction * figures.area_m2) {
      ++figures.significant_components;
    }
  }
  if (figures.area_m2 > 0.0) figures.largest_component_fraction = largest / figures.area_m2;
  return figures;
}

std::string likelyUnitError(double extent_m, double min_extent_m, double max_extent_m) {
  struct Unit {
    const char* name;
    double to_metres;
  };
  static constexpr Unit kUnits[] = {{"millimetres", 1e-3},
                                    {"centimetres", 1e-2},
                                    {"inches", 0.0254},
                                    {"metres scaled to mm twice", 1e3}};
  if (!(extent_m > 0.0) || !std::isfinite(extent_m)) return "";
  for (const Unit& unit : kUnits) {
    const double scaled = extent_m * unit.to_metres;
    if (scaled >= min_extent_m && scaled <= max_extent_m) {
      return std::string("likely ") + unit.name + ": x " + number(unit.to_metres) + " gives " +
             number(scaled) + " m";
    }
  }
  return "";
}

std::optional<std::string> checkPlausibility(const TriangleMesh& mesh,
                                             const PlausibilityLimits& limits,
                                             MeshPlausibilityFigures* figures_out) {
  if (!limits.up.allFinite() || limits.up.norm() < 1e-9) {
    return "plausibility: up = " + vector(limits.up) + " is not a direction";
  }
  const MeshPlausibilityFigures f = measurePlausibility(
      mesh, limits.up, limits.significant_component_fraction, limits.vertical_face_cos);
  if (figures_out) *figures_out = f;
  const std::string prefix = "plausibility: ";
  if (f.triangles == 0) return prefix + "empty: 0 triangles";

  // Size and units first: a mesh in the wrong units fails everything else for that reason.
  if (f.extent_m > limits.max_extent_m) {
    const std::string units = likelyUnitError(f.extent_m, limits.min_extent_m, limits.max_extent_m);
    return prefix + "huge: extent " + number(f.extent_m) + " m > max_extent_m " +
           number(limits.max_extent_m) + " (wrong units? " +
           (units.empty() ? std::string("no common unit brings it into range") : units) + ")";
  }
  if (f.extent_m < limits.min_extent_m) {
    const std::string units = likelyUnitError(f.extent_m, limits.min_extent_m, limits.max_extent_m);
    return prefix + "tiny: extent " + number(f.extent_m) + " m < min_extent_m " +
           number(limits.min_extent_m) + " (smaller than the scan region" +
           (units.empty() ? std::string("") : "; wrong units? " + units) + ")";
  }
  if (f.area_m2 < limits.min_area_m2) {
    return prefix + "tiny: area " + number(f.area_m2) + " m^2 < min_area_m2 " +
           number(limits.min_area_m2) + " (smaller than the scan region)";
  }
  if (limits.workspace && !limits.workspace->contains(f.centre)) {
    return prefix + "outside the workspace: centre " + vector(f.centre) + " m is not in " +
           vector(limits.workspace->min()) + " .. " + vector(limits.workspace->max());
  }
  if (limits.expected_centre) {
    const double offset = (f.centre - *limits.expected_centre).norm();
    if (!(offset <= limits.max_centre_offset_m)) {
      return prefix + "far from the plane centre: centre " + vector(f.centre) + " m is " +
             number(offset) + " m from " + vector(*limits.expected_centre) +
             " (max_centre_offset_m " + number(limits.max_centre_offset_m) + ")";
    }
  }

  // Topology.
  const double shared_fraction =
      f.edges > 0 ? static_cast<double>(f.shared_edges) / static_cast<double>(f.edges) : 0.0;
  if (shared_fraction < limits.min_shared_edge_fraction) {
    return prefix + "soup: " + std::to_string(f.shared_edges) + " of " + std::to_string(f.edges) +
           " edges shared by two triangles (" + percent(shared_fraction) +
           ", need >= " + percent(limits.min_shared_edge_fraction) + "): unwelded triangles";
  }
  if (f.non_manifold_edges > limits.max_non_manifold_edges) {
    return prefix + "non-manifold: " + std::to_string(f.non_manifold_edges) + " of " +
           std::to_string(f.edges) + " edges are in three or more triangles (max " +
           std::to_string(limits.max_non_manifold_edges) + ")";
  }
  if (limits.refuse_closed && f.boundary_edges == 0) {
    return prefix + "closed: 0 boundary edges of " + std::to_string(f.edges) +
           " (watertight); the chart needs an open surface to scan (cut the region first)";
  }
  if (f.significant_components > 1) {
    return prefix + "disconnected: " + std::to_string(f.significant_components) +
           " pieces with >= " + percent(limits.significant_component_fraction) +
           " of the area each (" + std::to_string(f.components) +
           " components in all; the largest has " + percent(f.largest_component_fraction) + ")";
  }
  if (f.inconsistent_edges > limits.max_inconsistent_edges) {
    return prefix + "inconsistent winding: " + std::to_string(f.inconsistent_edges) + " of " +
           std::to_string(f.shared_edges) +
           " shared edges run the same way in both triangles (max " +
           std::to_string(limits.max_inconsistent_edges) + "): part of the surface is flipped";
  }

  // Orientation against up.
  if (f.vertical_area_fraction > limits.max_vertical_area_fraction) {
    return prefix + "vertical wall: " + percent(f.vertical_area_fraction) +
           " of the area faces more than " +
           number(std::acos(std::clamp(limits.vertical_face_cos, -1.0, 1.0)) * 180.0 / M_PI) +
           " deg away from up " + vector(limits.up.normalized()) + " (max " +
           percent(limits.max_vertical_area_fraction) + ")";
  }
  if (f.up_alignment < limits.min_up_alignment) {
    // A mean normal that cancels out is a closed (or folded) surface, not a flipped one: its
    // faces point every way.
    const bool cancels = std::abs(f.up_alignment) < 0.05;
    return prefix +
           (cancels ? "no facing side (a closed or folded surface: cut the scan region out of it)"
                    : (f.up_alignment < 0.0 ? "flipped normals" : "not facing up")) +
           ": mean face normal . up = " + number(f.up_alignment) +
           " (need >= " + number(limits.min_up_alignment) + ", up " +
           vector(limits.up.normalized()) + ")";
  }
  return std::nullopt;
}

}  // namespace ius::geometry
