#include "perception/fusion/marching_cubes.hpp"

#include <algorithm>
#include <tuple>
#include <unordered_map>

namespace ius::perception {
namespace {

using CaseTable = std::array<std::vector<std::array<std::int8_t, 3>>, 256>;

int edgeBetween(int a, int b) {
  for (int e = 0; e < 12; ++e) {
    if ((kCubeEdges[e][0] == a && kCubeEdges[e][1] == b) ||
        (kCubeEdges[e][0] == b && kCubeEdges[e][1] == a))
      return e;
  }
  return -1;
}

// True if cube edges a and b lie on one cube face (their corners agree on one axis bit).
bool shareFace(int a, int b) {
  const int corners[4] = {kCubeEdges[a][0], kCubeEdges[a][1], kCubeEdges[b][0], kCubeEdges[b][1]};
  for (int axis = 0; axis < 3; ++axis) {
    int ones = 0;
    for (int c : corners) ones += (c >> axis) & 1;
    if (ones == 0 || ones == 4) return true;
  }
  return false;
}

// Fans the loop from an apex none of whose diagonals lies on a cube face: such a diagonal would
// also be one in the neighbouring cube, and four triangles would share that edge.
std::vector<std::array<std::int8_t, 3>> triangulateLoop(const std::vector<int>& loop) {
  const size_t n = loop.size();
  size_t apex = 0;
  for (size_t a = 0; a < n; ++a) {
    bool ok = true;
    for (size_t d = 2; d + 1 < n && ok; ++d) ok = !shareFace(loop[a], loop[(a + d) % n]);
    if (ok) {
      apex = a;
      break;
    }
  }
  std::vector<std::array<std::int8_t, 3>> triangles;
  for (size_t t = 1; t + 1 < n; ++t) {
    triangles.push_back({std::int8_t(loop[apex]), std::int8_t(loop[(apex + t) % n]),
                         std::int8_t(loop[(apex + t + 1) % n])});
  }
  return triangles;
}

CaseTable buildTable() {
  // The six faces' corners, counter-clockwise seen from outside: for the face normal to axis a
  // at side s, with (u, v, a) right-handed, the (u, v) square's CCW order for the +a face and its
  // reverse for the -a face.
  std::array<std::array<int, 4>, 6> faces{};
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    for (int s = 0; s < 2; ++s) {
      const int uv[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      std::array<int, 4> f{};
      for (int q = 0; q < 4; ++q) {
        const int r = s ? q : 3 - q;
        f[q] = (s << a) | (uv[r][0] << u) | (uv[r][1] << v);
      }
      faces[a * 2 + s] = f;
    }
  }
  CaseTable table;
  for (int mask = 1; mask < 255; ++mask) {
    auto positive = [&](int c) { return (mask >> c) & 1; };
    // next[start edge] = end edge of the face segment leaving it.
    std::array<int, 12> next;
    next.fill(-1);
    for (const auto& f : faces) {
      for (int q = 0; q < 4; ++q) {
        // A run of positive corners ends at f[q] (f[q + 1] negative): the contour leaves the edge
        // (f[q], f[q + 1]) and reaches the edge before the run's first corner.
        if (!positive(f[q]) || positive(f[(q + 1) % 4])) continue;
        int first = q;
        while (positive(f[(first + 3) % 4])) first = (first + 3) % 4;
        next[edgeBetween(f[q], f[(q + 1) % 4])] = edgeBetween(f[(first + 3) % 4], f[first]);
      }
    }
    std::array<bool, 12> used{};
    for (int start = 0; start < 12; ++start) {
      if (next[start] < 0 || used[start]) continue;
      std::vector<int> loop;
      for (int e = start; !used[e]; e = next[e]) {
        used[e] = true;
        loop.push_back(e);
      }
      for (const auto& t : triangulateLoop(loop)) table[mask].push_back(t);
    }
  }
  return table;
}

}  // namespace

const std::vector<std::array<std::int8_t, 3>>& marchingCubesCase(int mask) {
  static const CaseTable table = buildTable();
  return table[static_cast<size_t>(mask & 255)];
}

double minTriangleArea(double voxel_m) {
  // Well above validateMesh's 1e-14 m^2 floor (round-off on a vertex must not bring a kept
  // triangle under it), and far below a real facet (about voxel^2 / 4).
  return std::max(1e-13, 1e-7 * voxel_m * voxel_m);
}

Mesh extractSurface(const TsdfVolume& volume, float min_weight) {
  Mesh mesh;
  constexpr int B = TsdfVolume::kBrick;
  const int nx = volume.nx(), ny = volume.ny(), nz = volume.nz();
  const double min_double_area = 2.0 * minTriangleArea(volume.voxel());
  // Bricks in (k, j, i) order, so that the mesh does not depend on the allocation order.
  std::vector<int> order(volume.brickCount());
  for (size_t b = 0; b < order.size(); ++b) order[b] = static_cast<int>(b);
  auto coordKey = [&](int b) {
    const Eigen::Vector3i& c = volume.brickCoord(static_cast<size_t>(b));
    return std::make_tuple(c.z(), c.y(), c.x());
  };
  std::sort(order.begin(), order.end(), [&](int a, int b) { return coordKey(a) < coordKey(b); });
  // A grid edge is (its lower corner, axis): one vertex per crossed edge, shared by the four
  // cubes around it.
  std::unordered_map<std::uint64_t, int> edge_vertex;
  edge_vertex.reserve(1 << 16);
  float f[8];
  int corner_index[8][3];
  for (int b : order) {
    const Eigen::Vector3i bc = volume.brickCoord(static_cast<size_t>(b));
    // This brick and its +x/+y/+z neighbours (cubes on the brick's upper faces reach into them).
    const float* tsdf_of[8];
    const float* weight_of[8];
    for (int nb = 0; nb < 8; ++nb) {
      const int id = nb == 0 ? b
                             : volume.findBrick(bc.x() + (nb & 1), bc.y() + ((nb >> 1) & 1),
                                                bc.z() + ((nb >> 2) & 1));
      tsdf_of[nb] = id < 0 ? nullptr : volume.brickTsdf(static_cast<size_t>(id));
      weight_of[nb] = id < 0 ? nullptr : volume.brickWeight(static_cast<size_t>(id));
    }
    const int ib = bc.x() * B, jb = bc.y() * B, kb = bc.z() * B;
    for (int k = kb; k < std::min(kb + B, nz - 1); ++k) {
      for (int j = jb; j < std::min(jb + B, ny - 1); ++j) {
        for (int i = ib; i < std::min(ib + B, nx - 1); ++i) {
          int mask = 0;
          bool observed = true;
          for (int c = 0; c < 8 && observed; ++c) {
            corner_index[c][0] = i + (c & 1);
            corner_index[c][1] = j + ((c >> 1) & 1);
            corner_index[c][2] = k + ((c >> 2) & 1);
            const int li = corner_index[c][0] - ib, lj = corner_index[c][1] - jb,
                      lk = corner_index[c][2] - kb;
            const int nb = (li >= B) | ((lj >= B) << 1) | ((lk >= B) << 2);
            if (!weight_of[nb]) {
              observed = false;
              break;
            }
            const int offset = ((lk % B) * B + (lj % B)) * B + (li % B);
            observed = weight_of[nb][offset] >= min_weight;
            f[c] = tsdf_of[nb][offset];
            if (f[c] >= 0) mask |= 1 << c;
          }
          if (!observed || mask == 0 || mask == 255) continue;
          int edge_vertex_id[12];
          auto vertexOn = [&](int e) {
            const int a = kCubeEdges[e][0], bb = kCubeEdges[e][1];  // bb = a + one axis bit
            const int axis = (bb - a) == 1 ? 0 : (bb - a) == 2 ? 1 : 2;
            const int* pa = corner_index[a];
            const std::uint64_t key =
                ((static_cast<std::uint64_t>(pa[2]) << 40) |
                 (static_cast<std::uint64_t>(pa[1]) << 20) | static_cast<std::uint64_t>(pa[0]))
                    << 2 |
                static_cast<std::uint64_t>(axis);
            auto [it, inserted] =
                edge_vertex.try_emplace(key, static_cast<int>(mesh.vertices.size()));
            if (inserted) {
              const double s = f[a] / (f[a] - f[bb]);  // zero crossing from a toward bb
              Eigen::Vector3d p(pa[0], pa[1], pa[2]);
              p[axis] += s;
              mesh.vertices.push_back(volume.voxelCentre(p.x(), p.y(), p.z()));
            }
            return it->second;
          };
          const auto& triangles = marchingCubesCase(mask);
          for (int e = 0; e < 12; ++e) edge_vertex_id[e] = -1;
          for (const auto& t : triangles) {
            int v[3];
            for (int a = 0; a < 3; ++a) {
              int& id = edge_vertex_id[t[a]];
              if (id < 0) id = vertexOn(t[a]);
              v[a] = id;
            }
            // Zero crossings on or near corners make coincident or collinear vertices: such a
            // sliver has no usable normal and the control side's validation refuses it.
            if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
            const Eigen::Vector3d& p0 = mesh.vertices[v[0]];
            if ((mesh.vertices[v[1]] - p0).cross(mesh.vertices[v[2]] - p0).norm() < min_double_area)
              continue;
            mesh.triangles.emplace_back(v[0], v[1], v[2]);
          }
        }
      }
    }
  }
  return mesh;
}

}  // namespace ius::perception
