#include "perception/fusion/marching_tetrahedra.hpp"

#include <array>
#include <unordered_map>

namespace ius::perception {
namespace {

// Corner c of a cube is at offset (c & 1, (c >> 1) & 1, (c >> 2) & 1). The Kuhn tetrahedra are the
// monotone paths 0 -> 7 through one axis at a time, one per permutation of the axes.
constexpr std::array<std::array<int, 4>, 6> kTets = {
    {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}}};

}  // namespace

Mesh extractSurface(const TsdfVolume& volume, float min_weight) {
  Mesh mesh;
  const int nx = volume.nx(), ny = volume.ny(), nz = volume.nz();
  // Every tetrahedron edge joins a corner p to p + delta with delta in {0,1}^3, so (index of p,
  // delta code) names it uniquely across the grid.
  std::unordered_map<std::uint64_t, int> edge_vertex;
  edge_vertex.reserve(1 << 16);
  auto vertexOn = [&](int i, int j, int k, int c0, int c1, float f0, float f1) {
    const int lo = std::min(c0, c1), hi = std::max(c0, c1);
    const int delta = hi - lo;  // corners along a monotone edge differ by their bit pattern
    const std::uint64_t key = (static_cast<std::uint64_t>(volume.index(
                                   i + (lo & 1), j + ((lo >> 1) & 1), k + ((lo >> 2) & 1)))
                               << 3) |
                              static_cast<std::uint64_t>(delta);
    auto [it, inserted] = edge_vertex.try_emplace(key, static_cast<int>(mesh.vertices.size()));
    if (inserted) {
      const double s = f0 / (f0 - f1);  // zero crossing from c0 toward c1
      const Eigen::Vector3d p0(i + (c0 & 1), j + ((c0 >> 1) & 1), k + ((c0 >> 2) & 1));
      const Eigen::Vector3d p1(i + (c1 & 1), j + ((c1 >> 1) & 1), k + ((c1 >> 2) & 1));
      const Eigen::Vector3d p = p0 + s * (p1 - p0);
      mesh.vertices.push_back(volume.voxelCentre(p.x(), p.y(), p.z()));
    }
    return it->second;
  };
  auto emit = [&](int a, int b, int c, const Eigen::Vector3d& toward_positive) {
    const Eigen::Vector3d& pa = mesh.vertices[a];
    const Eigen::Vector3d n = (mesh.vertices[b] - pa).cross(mesh.vertices[c] - pa);
    if (n.squaredNorm() == 0.0) return;
    if (n.dot(toward_positive) >= 0) {
      mesh.triangles.emplace_back(a, b, c);
    } else {
      mesh.triangles.emplace_back(a, c, b);
    }
  };

  float f[8];
  Eigen::Vector3d corner_pos[8];
  for (int c = 0; c < 8; ++c) corner_pos[c] = Eigen::Vector3d(c & 1, (c >> 1) & 1, (c >> 2) & 1);
  const Eigen::Matrix3d to_base = volume.roi().base_T_grid.linear();
  for (int k = 0; k + 1 < nz; ++k) {
    for (int j = 0; j + 1 < ny; ++j) {
      for (int i = 0; i + 1 < nx; ++i) {
        bool observed = true, pos = false, neg = false;
        for (int c = 0; c < 8 && observed; ++c) {
          const int ci = i + (c & 1), cj = j + ((c >> 1) & 1), ck = k + ((c >> 2) & 1);
          observed = volume.weight(ci, cj, ck) >= min_weight;
          f[c] = volume.tsdf(ci, cj, ck);
          (f[c] < 0 ? neg : pos) = true;
        }
        if (!observed || !pos || !neg) continue;
        for (const auto& tet : kTets) {
          int inside[4], outside[4], ni = 0, no = 0;
          for (int c : tet) (f[c] < 0 ? inside[ni++] : outside[no++]) = c;
          if (ni == 0 || no == 0) continue;
          Eigen::Vector3d dir = Eigen::Vector3d::Zero();
          for (int a = 0; a < no; ++a) dir += corner_pos[outside[a]] / no;
          for (int a = 0; a < ni; ++a) dir -= corner_pos[inside[a]] / ni;
          dir = to_base * dir;
          if (ni == 1 || no == 1) {
            const int apex = ni == 1 ? inside[0] : outside[0];
            const int* others = ni == 1 ? outside : inside;
            int v[3];
            for (int a = 0; a < 3; ++a)
              v[a] = vertexOn(i, j, k, apex, others[a], f[apex], f[others[a]]);
            emit(v[0], v[1], v[2], dir);
          } else {
            // Two inside, two outside: a quad through the four crossing edges.
            const int a0 = vertexOn(i, j, k, inside[0], outside[0], f[inside[0]], f[outside[0]]);
            const int a1 = vertexOn(i, j, k, inside[0], outside[1], f[inside[0]], f[outside[1]]);
            const int b1 = vertexOn(i, j, k, inside[1], outside[1], f[inside[1]], f[outside[1]]);
            const int b0 = vertexOn(i, j, k, inside[1], outside[0], f[inside[1]], f[outside[0]]);
            emit(a0, a1, b1, dir);
            emit(a0, b1, b0, dir);
          }
        }
      }
    }
  }
  return mesh;
}

}  // namespace ius::perception
