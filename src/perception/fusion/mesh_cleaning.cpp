#include "perception/fusion/mesh_cleaning.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <sstream>
#include <tuple>
#include <unordered_map>
#include <unordered_set>

#include "geometry/taubin_smoothing.hpp"

namespace ius::perception {
namespace {

std::uint64_t edgeKey(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
         static_cast<std::uint32_t>(b);
}

int findRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

Mesh compact(const Mesh& mesh) {
  Mesh out;
  std::vector<int> remap(mesh.vertices.size(), -1);
  for (const auto& t : mesh.triangles) {
    Eigen::Vector3i n;
    for (int k = 0; k < 3; ++k) {
      int& r = remap[t[k]];
      if (r < 0) {
        r = static_cast<int>(out.vertices.size());
        out.vertices.push_back(mesh.vertices[t[k]]);
      }
      n[k] = r;
    }
    out.triangles.push_back(n);
  }
  return out;
}

Mesh largestComponent(const Mesh& mesh) {
  // Edge-connected, as the control side's plausibility counts pieces: two sheets touching at one
  // vertex are two pieces. Union-find over triangles, joined across each shared edge.
  const int n = static_cast<int>(mesh.triangles.size());
  std::vector<int> parent(static_cast<size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  std::unordered_map<std::uint64_t, int> first_on_edge;
  first_on_edge.reserve(mesh.triangles.size() * 2);
  for (int t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[static_cast<size_t>(t)];
    for (int k = 0; k < 3; ++k) {
      const int a = tri[k], b = tri[(k + 1) % 3];
      auto [it, inserted] = first_on_edge.try_emplace(edgeKey(std::min(a, b), std::max(a, b)), t);
      if (!inserted) parent[findRoot(parent, t)] = findRoot(parent, it->second);
    }
  }
  std::unordered_map<int, double> area;
  for (int t = 0; t < n; ++t) {
    const auto& tri = mesh.triangles[static_cast<size_t>(t)];
    area[findRoot(parent, t)] += (mesh.vertices[tri[1]] - mesh.vertices[tri[0]])
                                     .cross(mesh.vertices[tri[2]] - mesh.vertices[tri[0]])
                                     .norm();
  }
  int best = -1;
  double best_area = -1.0;
  for (const auto& [root, a] : area) {
    if (a > best_area || (a == best_area && root < best)) {
      best = root;
      best_area = a;
    }
  }
  Mesh kept;
  kept.vertices = mesh.vertices;
  for (int t = 0; t < n; ++t) {
    if (findRoot(parent, t) == best)
      kept.triangles.push_back(mesh.triangles[static_cast<size_t>(t)]);
  }
  return compact(kept);
}

int repairForGate(Mesh& mesh, double min_area_m2) {
  const size_t before = mesh.triangles.size();
  // 1. Degenerate: a repeated vertex or an area under the floor.
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    const Eigen::Vector3d& p0 = mesh.vertices[t[0]];
    const double area = 0.5 * (mesh.vertices[t[1]] - p0).cross(mesh.vertices[t[2]] - p0).norm();
    if (!(area >= min_area_m2)) continue;
    kept.push_back(t);
  }
  // 2. The same three vertices more than once (a fold, or a copy): all copies go.
  auto sortedKey = [](Eigen::Vector3i t) {
    std::sort(t.data(), t.data() + 3);
    return std::make_tuple(t[0], t[1], t[2]);
  };
  std::map<std::tuple<int, int, int>, int> copies;
  for (const auto& t : kept) ++copies[sortedKey(t)];
  std::vector<Eigen::Vector3i> unique;
  for (const auto& t : kept) {
    if (copies[sortedKey(t)] == 1) unique.push_back(t);
  }
  // 3. Edges in three or more triangles, or in two that run it the same way: the triangles on
  // them go (dropping triangles only lowers the other edges' counts, so one pass is enough).
  struct EdgeUse {
    int count = 0;
    int forward = 0;  // runs a -> b with a < b
  };
  std::unordered_map<std::uint64_t, EdgeUse> uses;
  uses.reserve(unique.size() * 2);
  for (const auto& t : unique) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      EdgeUse& u = uses[edgeKey(std::min(a, b), std::max(a, b))];
      ++u.count;
      u.forward += a < b;
    }
  }
  auto bad = [&](int a, int b) {
    const EdgeUse& u = uses[edgeKey(std::min(a, b), std::max(a, b))];
    return u.count > 2 || (u.count == 2 && u.forward != 1);
  };
  mesh.triangles.clear();
  for (const auto& t : unique) {
    if (bad(t[0], t[1]) || bad(t[1], t[2]) || bad(t[2], t[0])) continue;
    mesh.triangles.push_back(t);
  }
  return static_cast<int>(before - mesh.triangles.size());
}

int boundaryEdgeCount(const Mesh& mesh) {
  std::unordered_map<std::uint64_t, int> uses;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      ++uses[edgeKey(std::min(a, b), std::max(a, b))];
    }
  }
  int n = 0;
  for (const auto& [key, c] : uses) n += (c == 1);
  return n;
}

int fillSmallHoles(Mesh& mesh, int max_hole_edges, double min_area_m2) {
  // Directed boundary edges: a half-edge a->b whose twin b->a does not exist.
  std::unordered_set<std::uint64_t> half;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) half.insert(edgeKey(t[k], t[(k + 1) % 3]));
  }
  // Holes run opposite to the faces around them: boundary next map b -> a for each a->b.
  std::unordered_map<int, int> next;
  std::unordered_set<int> ambiguous;
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      if (half.count(edgeKey(b, a))) continue;
      if (!next.emplace(b, a).second) ambiguous.insert(b);
    }
  }
  int filled = 0;
  std::unordered_set<int> visited;
  for (const auto& [start, unused] : next) {
    (void)unused;
    if (visited.count(start) || ambiguous.count(start)) continue;
    std::vector<int> loop;
    int v = start;
    bool ok = true;
    while (true) {
      if (ambiguous.count(v) || visited.count(v)) {
        ok = v == start && !loop.empty();
        break;
      }
      visited.insert(v);
      loop.push_back(v);
      const auto it = next.find(v);
      if (it == next.end() || static_cast<int>(loop.size()) > max_hole_edges + 1) {
        ok = false;
        break;
      }
      v = it->second;
    }
    if (!ok || loop.size() < 3 || static_cast<int>(loop.size()) > max_hole_edges) continue;
    // Fan from the loop's centroid, following the loop's direction (which matches the faces).
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (int x : loop) centroid += mesh.vertices[x] / double(loop.size());
    bool fan_ok = true;
    for (size_t i = 0; i < loop.size() && fan_ok; ++i) {
      const Eigen::Vector3d& a = mesh.vertices[loop[i]];
      const Eigen::Vector3d& b = mesh.vertices[loop[(i + 1) % loop.size()]];
      fan_ok = 0.5 * (b - a).cross(centroid - a).norm() >= min_area_m2;
    }
    if (!fan_ok) continue;  // a flat or folded loop: left open rather than filled with slivers
    const int c = static_cast<int>(mesh.vertices.size());
    mesh.vertices.push_back(centroid);
    for (size_t i = 0; i < loop.size(); ++i) {
      mesh.triangles.emplace_back(loop[i], loop[(i + 1) % loop.size()], c);
    }
    ++filled;
  }
  return filled;
}

Mesh clusterDecimate(const Mesh& mesh, double cell_m) {
  std::unordered_map<std::uint64_t, int> cell_of;
  std::vector<int> cluster(mesh.vertices.size());
  std::vector<Eigen::Vector3d> sum;
  std::vector<int> count;
  for (size_t i = 0; i < mesh.vertices.size(); ++i) {
    const Eigen::Vector3d& p = mesh.vertices[i];
    const auto q = [&](int a) {
      return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p[a] / cell_m)) +
                                        (1 << 20)) &
             0x1FFFFF;
    };
    const std::uint64_t key = (q(0) << 42) | (q(1) << 21) | q(2);
    auto [it, inserted] = cell_of.try_emplace(key, static_cast<int>(sum.size()));
    if (inserted) {
      sum.push_back(Eigen::Vector3d::Zero());
      count.push_back(0);
    }
    cluster[i] = it->second;
    sum[it->second] += p;
    ++count[it->second];
  }
  Mesh out;
  for (size_t c = 0; c < sum.size(); ++c) out.vertices.push_back(sum[c] / count[c]);
  std::unordered_set<std::uint64_t> seen;
  for (const auto& t : mesh.triangles) {
    Eigen::Vector3i n(cluster[t[0]], cluster[t[1]], cluster[t[2]]);
    if (n[0] == n[1] || n[1] == n[2] || n[0] == n[2]) continue;
    // Canonical rotation (keeps orientation) to drop duplicates.
    int r = 0;
    if (n[1] < n[r]) r = 1;
    if (n[2] < n[r]) r = 2;
    const Eigen::Vector3i c(n[r], n[(r + 1) % 3], n[(r + 2) % 3]);
    const std::uint64_t key = (static_cast<std::uint64_t>(c[0]) << 42) ^
                              (static_cast<std::uint64_t>(c[1]) << 21) ^
                              static_cast<std::uint64_t>(c[2]);
    if (!seen.insert(key).second) continue;
    out.triangles.push_back(n);
  }
  return compact(out);
}

Mesh cleanPhantomMesh(const Mesh& raw, const CleaningOptions& o, CleaningReport* report) {
  CleaningReport r;
  r.input_triangles = static_cast<int>(raw.triangles.size());
  const Eigen::Vector3d n = o.plane_normal.normalized();
  Mesh above;
  above.vertices = raw.vertices;
  for (const auto& t : raw.triangles) {
    const Eigen::Vector3d c = (raw.vertices[t[0]] + raw.vertices[t[1]] + raw.vertices[t[2]]) / 3.0;
    if (o.drop_table && n.dot(c - o.plane_point) < o.table_band_m) {
      ++r.table_triangles;
    } else {
      above.triangles.push_back(t);
    }
  }
  r.repaired_triangles = repairForGate(above, o.min_triangle_area_m2);
  Mesh mesh = above.triangles.empty() ? Mesh{} : largestComponent(above);
  r.dropped_component_triangles =
      static_cast<int>(above.triangles.size()) - static_cast<int>(mesh.triangles.size());
  r.holes_filled = fillSmallHoles(mesh, o.max_hole_edges, o.min_triangle_area_m2);
  r.repaired_triangles += repairForGate(mesh, o.min_triangle_area_m2);
  if (static_cast<int>(mesh.triangles.size()) > o.triangle_budget && !mesh.vertices.empty()) {
    // Mean edge length sets the first cell; grow it until the budget holds.
    double edge = 0.0;
    for (const auto& t : mesh.triangles) edge += (mesh.vertices[t[0]] - mesh.vertices[t[1]]).norm();
    double cell = 1.2 * edge / double(mesh.triangles.size()) *
                  std::sqrt(double(mesh.triangles.size()) / o.triangle_budget);
    // Clustering merges vertices: folds, slivers and edges in three triangles appear; they are
    // repaired and the largest piece kept, so what leaves here passes the control side's gate.
    auto decimate = [&](double cell_m) {
      Mesh d = clusterDecimate(mesh, cell_m);
      const int removed = repairForGate(d, o.min_triangle_area_m2);
      d = d.triangles.empty() ? Mesh{} : largestComponent(d);
      return std::make_pair(std::move(d), removed);
    };
    auto [decimated, removed] = decimate(cell);
    while (static_cast<int>(decimated.triangles.size()) > o.triangle_budget) {
      cell *= 1.15;
      std::tie(decimated, removed) = decimate(cell);
    }
    r.cluster_cell_m = cell;
    r.repaired_triangles += removed;
    mesh = std::move(decimated);
  }
  if (o.smoothing_iterations > 0) {
    geometry::TaubinParams smoothing;
    smoothing.iterations = o.smoothing_iterations;
    geometry::taubinSmooth(mesh, smoothing);
    // Moving vertices can flatten a sliver below the gate's area floor: repaired as above.
    r.repaired_triangles += repairForGate(mesh, o.min_triangle_area_m2);
  }
  r.output_triangles = static_cast<int>(mesh.triangles.size());
  if (report) *report = r;
  return mesh;
}

std::string CleaningReport::summary() const {
  std::ostringstream s;
  s << "cleaning: " << input_triangles << " triangles in, " << table_triangles << " table, "
    << dropped_component_triangles << " in other components, " << repaired_triangles
    << " repaired away, " << holes_filled << " holes filled, " << output_triangles << " out";
  if (cluster_cell_m > 0) s << " (clustered at " << cluster_cell_m * 1e3 << " mm)";
  return s.str();
}

}  // namespace ius::perception
