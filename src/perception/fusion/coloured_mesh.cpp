#include "perception/fusion/coloured_mesh.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>

namespace ius::perception {

VertexColours sampleVertexColours(const TsdfVolume& volume, const Mesh& mesh) {
  VertexColours out;
  if (!volume.hasColor()) return out;
  out.reserve(mesh.vertices.size());
  const Eigen::Isometry3d grid_T_base = volume.roi().base_T_grid.inverse();
  for (const Eigen::Vector3d& p : mesh.vertices) {
    // Continuous voxel coordinates (voxel centres at integers).
    const Eigen::Vector3d g = grid_T_base * p / volume.voxel() - Eigen::Vector3d::Constant(0.5);
    const int i0 = int(std::floor(g.x())), j0 = int(std::floor(g.y())), k0 = int(std::floor(g.z()));
    const Eigen::Vector3d f = g - Eigen::Vector3d(i0, j0, k0);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    double total = 0.0;
    for (int c = 0; c < 8; ++c) {
      const int i = i0 + (c & 1), j = j0 + ((c >> 1) & 1), k = k0 + ((c >> 2) & 1);
      if (volume.weight(i, j, k) <= 0.0f) continue;
      const auto rgb = volume.color(i, j, k);
      if (rgb[0] == 0 && rgb[1] == 0 && rgb[2] == 0) continue;  // no colour seen there
      const double w = ((c & 1) ? f.x() : 1 - f.x()) * ((c & 2) ? f.y() : 1 - f.y()) *
                       ((c & 4) ? f.z() : 1 - f.z());
      sum += w * Eigen::Vector3d(rgb[0], rgb[1], rgb[2]);
      total += w;
    }
    std::array<std::uint8_t, 3> rgb{0, 0, 0};
    if (total > 0) {
      for (int ch = 0; ch < 3; ++ch)
        rgb[ch] = static_cast<std::uint8_t>(std::clamp(std::lround(sum[ch] / total), 0L, 255L));
    }
    out.push_back(rgb);
  }
  return out;
}

std::optional<std::string> writeColouredPly(const Mesh& mesh, const VertexColours& rgb,
                                            const std::string& path, bool binary) {
  if (rgb.size() != mesh.vertices.size()) {
    return "coloured PLY " + path + ": " + std::to_string(rgb.size()) + " colours for " +
           std::to_string(mesh.vertices.size()) + " vertices";
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) return "coloured PLY " + path + ": cannot open for writing";
  out << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\n"
      << "comment ius perception fused mesh, metres, RGB per vertex\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property double x\nproperty double y\nproperty double z\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      << "element face " << mesh.triangles.size() << "\n"
      << "property list uchar int vertex_indices\nend_header\n";
  if (binary) {
    static_assert(std::endian::native == std::endian::little, "binary PLY writer assumes LE");
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      const double xyz[3] = {mesh.vertices[v].x(), mesh.vertices[v].y(), mesh.vertices[v].z()};
      out.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
      out.write(reinterpret_cast<const char*>(rgb[v].data()), 3);
    }
    for (const auto& t : mesh.triangles) {
      const unsigned char three = 3;
      const std::int32_t idx[3] = {t[0], t[1], t[2]};
      out.write(reinterpret_cast<const char*>(&three), 1);
      out.write(reinterpret_cast<const char*>(idx), sizeof(idx));
    }
  } else {
    out.precision(17);
    for (size_t v = 0; v < mesh.vertices.size(); ++v) {
      out << mesh.vertices[v].x() << ' ' << mesh.vertices[v].y() << ' ' << mesh.vertices[v].z()
          << ' ' << int(rgb[v][0]) << ' ' << int(rgb[v][1]) << ' ' << int(rgb[v][2]) << '\n';
    }
    for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  }
  out.flush();
  if (!out) return "coloured PLY " + path + ": write failed";
  return std::nullopt;
}

}  // namespace ius::perception
