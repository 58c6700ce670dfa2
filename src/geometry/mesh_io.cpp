#include "geometry/mesh_io.hpp"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "geometry/ply_io.hpp"

namespace ius::geometry {

namespace {

std::string lowerExtension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find_first_of('/', dot) != std::string::npos) return "";
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

std::optional<std::string> finish(const std::string& path, TriangleMesh& parsed, TriangleMesh& mesh,
                                  const MeshLimits& limits) {
  if (auto error = validateMesh(parsed, limits)) return path + ": " + *error;
  mesh = std::move(parsed);
  return std::nullopt;
}

// Binary STL: 80-byte header, uint32 count, then 50 bytes per triangle. A file whose size
// matches that layout is binary, whatever its header says (many start with "solid").
bool looksBinary(const std::string& bytes, std::uint32_t& count) {
  if (bytes.size() < 84) return false;
  std::memcpy(&count, bytes.data() + 80, 4);
  return bytes.size() == 84 + 50ull * count;
}

}  // namespace

std::optional<std::string> readStl(const std::string& path, TriangleMesh& mesh,
                                   const MeshLimits& limits) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return path + ": cannot open";
  const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  TriangleMesh parsed;
  std::uint32_t count = 0;
  if (looksBinary(bytes, count)) {
    if (count > limits.max_triangles) {
      return path + ": " + std::to_string(count) + " triangles, over capacity " +
             std::to_string(limits.max_triangles);
    }
    parsed.vertices.reserve(3ull * count);
    parsed.triangles.reserve(count);
    for (std::uint32_t t = 0; t < count; ++t) {
      const char* record = bytes.data() + 84 + 50ull * t + 12;  // skip the facet normal
      float corners[9];
      std::memcpy(corners, record, sizeof(corners));
      for (int k = 0; k < 3; ++k) {
        parsed.vertices.emplace_back(corners[3 * k], corners[3 * k + 1], corners[3 * k + 2]);
      }
      const int base = static_cast<int>(3 * t);
      parsed.triangles.emplace_back(base, base + 1, base + 2);
    }
    return finish(path, parsed, mesh, limits);
  }
  // ASCII: solid ... facet normal ... outer loop / vertex x y z (x3) / endloop / endfacet ...
  std::istringstream text(bytes);
  std::string line;
  int line_number = 0, corners_in_facet = 0;
  bool saw_solid = false;
  while (std::getline(text, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string word;
    if (!(words >> word)) continue;
    if (word == "solid") {
      saw_solid = true;
    } else if (word == "vertex") {
      Eigen::Vector3d p;
      if (!(words >> p.x() >> p.y() >> p.z())) {
        return path + ": line " + std::to_string(line_number) + ": vertex needs three numbers: '" +
               line + "'";
      }
      parsed.vertices.push_back(p);
      ++corners_in_facet;
    } else if (word == "endloop") {
      if (corners_in_facet != 3) {
        return path + ": line " + std::to_string(line_number) + ": a facet has " +
               std::to_string(corners_in_facet) + " vertices, expected 3";
      }
      const int base = static_cast<int>(parsed.vertices.size()) - 3;
      parsed.triangles.emplace_back(base, base + 1, base + 2);
      corners_in_facet = 0;
    } else if (!saw_solid) {
      return path + ": neither binary STL (size " + std::to_string(bytes.size()) +
             " bytes does not match its triangle count) nor ASCII STL (no 'solid' line)";
    }
  }
  if (!saw_solid) return path + ": not an STL file (no 'solid' line, too short for binary)";
  return finish(path, parsed, mesh, limits);
}

std::optional<std::string> readObj(const std::string& path, TriangleMesh& mesh,
                                   const MeshLimits& limits) {
  std::ifstream file(path);
  if (!file) return path + ": cannot open";
  TriangleMesh parsed;
  std::string line;
  int line_number = 0;
  while (std::getline(file, line)) {
    ++line_number;
    std::istringstream words(line);
    std::string word;
    if (!(words >> word)) continue;
    if (word == "v") {
      Eigen::Vector3d p;
      if (!(words >> p.x() >> p.y() >> p.z())) {
        return path + ": line " + std::to_string(line_number) + ": v needs three numbers: '" +
               line + "'";
      }
      parsed.vertices.push_back(p);
    } else if (word == "f") {
      std::vector<int> polygon;
      std::string corner;
      while (words >> corner) {
        long index = 0;
        try {
          index = std::stol(corner.substr(0, corner.find('/')));
        } catch (const std::exception&) {
          return path + ": line " + std::to_string(line_number) + ": bad face index '" + corner +
                 "'";
        }
        // 1-based; negative counts back from the last vertex read so far.
        const long resolved =
            index > 0 ? index - 1 : static_cast<long>(parsed.vertices.size()) + index;
        if (index == 0 || resolved < 0 || resolved >= static_cast<long>(parsed.vertices.size())) {
          return path + ": line " + std::to_string(line_number) + ": face index " + corner +
                 " is out of range (" + std::to_string(parsed.vertices.size()) +
                 " vertices so far)";
        }
        polygon.push_back(static_cast<int>(resolved));
      }
      if (polygon.size() < 3) {
        return path + ": line " + std::to_string(line_number) + ": a face needs 3 vertices, got " +
               std::to_string(polygon.size());
      }
      for (std::size_t k = 1; k + 1 < polygon.size(); ++k) {
        parsed.triangles.emplace_back(polygon[0], polygon[k], polygon[k + 1]);
      }
    }
  }
  return finish(path, parsed, mesh, limits);
}

std::optional<std::string> readMesh(const std::string& path, TriangleMesh& mesh,
                                    const MeshLimits& limits) {
  const std::string ext = lowerExtension(path);
  if (ext == "ply") return readPly(path, mesh, limits);
  if (ext == "stl") return readStl(path, mesh, limits);
  if (ext == "obj") return readObj(path, mesh, limits);
  return path + ": extension '" + ext + "' is not one of ply, stl, obj";
}

std::optional<std::string> writeStl(const TriangleMesh& mesh, const std::string& path,
                                    StlFormat format) {
  std::ofstream file(path, std::ios::binary);
  if (!file) return path + ": cannot open for writing";
  auto normal = [&](const Eigen::Vector3i& tri) {
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    return Eigen::Vector3d((mesh.vertices[static_cast<std::size_t>(tri[1])] - a)
                               .cross(mesh.vertices[static_cast<std::size_t>(tri[2])] - a)
                               .normalized());
  };
  if (format == StlFormat::kBinary) {
    char header[80] = "ius-robot binary STL";
    file.write(header, 80);
    const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
    file.write(reinterpret_cast<const char*>(&count), 4);
    for (const Eigen::Vector3i& tri : mesh.triangles) {
      float record[12];
      const Eigen::Vector3d n = normal(tri);
      for (int i = 0; i < 3; ++i) record[i] = static_cast<float>(n[i]);
      for (int k = 0; k < 3; ++k) {
        for (int i = 0; i < 3; ++i) {
          record[3 + 3 * k + i] =
              static_cast<float>(mesh.vertices[static_cast<std::size_t>(tri[k])][i]);
        }
      }
      file.write(reinterpret_cast<const char*>(record), sizeof(record));
      const std::uint16_t attributes = 0;
      file.write(reinterpret_cast<const char*>(&attributes), 2);
    }
  } else {
    file << "solid ius\n" << std::setprecision(9);
    for (const Eigen::Vector3i& tri : mesh.triangles) {
      const Eigen::Vector3d n = normal(tri);
      file << "  facet normal " << n.x() << ' ' << n.y() << ' ' << n.z() << "\n    outer loop\n";
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d& p = mesh.vertices[static_cast<std::size_t>(tri[k])];
        file << "      vertex " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
      }
      file << "    endloop\n  endfacet\n";
    }
    file << "endsolid ius\n";
  }
  if (!file) return path + ": write failed";
  return std::nullopt;
}

std::optional<std::string> writeObj(const TriangleMesh& mesh, const std::string& path) {
  std::ofstream file(path);
  if (!file) return path + ": cannot open for writing";
  file << std::setprecision(17);
  for (const Eigen::Vector3d& p : mesh.vertices) {
    file << "v " << p.x() << ' ' << p.y() << ' ' << p.z() << '\n';
  }
  for (const Eigen::Vector3i& tri : mesh.triangles) {
    file << "f " << tri[0] + 1 << ' ' << tri[1] + 1 << ' ' << tri[2] + 1 << '\n';
  }
  if (!file) return path + ": write failed";
  return std::nullopt;
}

}  // namespace ius::geometry
