#include <catch2/catch.hpp>

#include <map>
#include <random>

#include "perception/fusion/marching_cubes.hpp"

using namespace ius::perception;

namespace {

Eigen::Vector3d cornerOffset(int c) {
  return Eigen::Vector3d(c & 1, (c >> 1) & 1, (c >> 2) & 1);
}

}  // namespace

TEST_CASE("Marching cubes table: every sign change is crossed, triangles face the positive side") {
  REQUIRE(marchingCubesCase(0).empty());
  REQUIRE(marchingCubesCase(255).empty());
  size_t max_triangles = 0;
  for (int mask = 1; mask < 255; ++mask) {
    const auto& tris = marchingCubesCase(mask);
    max_triangles = std::max(max_triangles, tris.size());
    std::array<bool, 12> used{};
    for (const auto& t : tris)
      for (int e : t) used[e] = true;
    for (int e = 0; e < 12; ++e) {
      const bool change = ((mask >> kCubeEdges[e][0]) & 1) != ((mask >> kCubeEdges[e][1]) & 1);
      INFO("mask " << mask << " edge " << e);
      REQUIRE(used[e] == change);
    }
    // With crossings at edge midpoints, the case's area vector points along the crossed edges'
    // negative-to-positive directions (the surface faces free space).
    Eigen::Vector3d area = Eigen::Vector3d::Zero(), toward_positive = Eigen::Vector3d::Zero();
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : tris) {
      Eigen::Vector3d p[3];
      for (int a = 0; a < 3; ++a) {
        p[a] = 0.5 * (cornerOffset(kCubeEdges[t[a]][0]) + cornerOffset(kCubeEdges[t[a]][1]));
        ++directed[{t[a], t[(a + 1) % 3]}];
      }
      REQUIRE((p[1] - p[0]).cross(p[2] - p[0]).norm() > 1e-9);
      area += (p[1] - p[0]).cross(p[2] - p[0]);
    }
    for (int e = 0; e < 12; ++e) {
      if (!used[e]) continue;
      const int a = kCubeEdges[e][0], b = kCubeEdges[e][1];
      toward_positive +=
          ((mask >> b) & 1) ? cornerOffset(b) - cornerOffset(a) : cornerOffset(a) - cornerOffset(b);
    }
    INFO("mask " << mask);
    if (toward_positive.norm() > 1e-9) REQUIRE(area.dot(toward_positive) > 0);
    // Fan diagonals (edges used both ways) never lie on a cube face, where the neighbouring cube
    // could put one too.
    for (const auto& [edge, count] : directed) {
      if (!directed.count({edge.second, edge.first})) continue;
      const int c[4] = {kCubeEdges[edge.first][0], kCubeEdges[edge.first][1],
                        kCubeEdges[edge.second][0], kCubeEdges[edge.second][1]};
      for (int axis = 0; axis < 3; ++axis) {
        int ones = 0;
        for (int corner : c) ones += (corner >> axis) & 1;
        INFO("diagonal " << edge.first << "-" << edge.second << " axis " << axis);
        REQUIRE((ones != 0 && ones != 4));
      }
    }
  }
  // Far fewer triangles per cube than the six tetrahedra's up to 12.
  REQUIRE(max_triangles <= 6);
  // One positive corner: one triangle; half the cube positive: a quad.
  REQUIRE(marchingCubesCase(1).size() == 1);
  REQUIRE(marchingCubesCase(0x0f).size() == 2);
}

TEST_CASE("Marching cubes on a random grid: closed, consistently oriented across cubes") {
  const int seed = GENERATE(5, 6, 7);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  const int n = 7;
  std::vector<float> f(n * n * n);
  for (auto& v : f) v = u(rng);
  auto at = [&](int i, int j, int k) { return f[(k * n + j) * n + i]; };
  // Vertices named by (lower corner, axis) of their grid edge; count each directed mesh edge.
  std::map<std::pair<long, long>, int> directed;
  int triangles = 0;
  for (int k = 0; k + 1 < n; ++k) {
    for (int j = 0; j + 1 < n; ++j) {
      for (int i = 0; i + 1 < n; ++i) {
        int mask = 0;
        for (int c = 0; c < 8; ++c)
          if (at(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)) >= 0) mask |= 1 << c;
        for (const auto& t : marchingCubesCase(mask)) {
          long v[3];
          for (int a = 0; a < 3; ++a) {
            const int lo = kCubeEdges[t[a]][0], hi = kCubeEdges[t[a]][1];
            const int axis = hi - lo == 1 ? 0 : hi - lo == 2 ? 1 : 2;
            const long corner =
                ((k + ((lo >> 2) & 1)) * n + (j + ((lo >> 1) & 1))) * n + (i + (lo & 1));
            v[a] = corner * 3 + axis;
          }
          for (int a = 0; a < 3; ++a) ++directed[{v[a], v[(a + 1) % 3]}];
          ++triangles;
        }
      }
    }
  }
  REQUIRE(triangles > 100);
  // Inside the grid every edge is used once each way: no cracks, no flipped neighbours.
  auto onBoundary = [&](long vertex) {
    const long corner = vertex / 3;
    const int axis = int(vertex % 3);
    const int c[3] = {int(corner % n), int((corner / n) % n), int(corner / (n * n))};
    for (int d = 0; d < 3; ++d)
      if (d != axis && (c[d] == 0 || c[d] == n - 1)) return true;
    return false;
  };
  int interior = 0;
  for (const auto& [edge, count] : directed) {
    if (onBoundary(edge.first) && onBoundary(edge.second)) continue;
    ++interior;
    INFO("edge " << edge.first << " -> " << edge.second);
    REQUIRE(count == 1);
    REQUIRE(directed.count({edge.second, edge.first}) == 1);
  }
  REQUIRE(interior > 100);
}
