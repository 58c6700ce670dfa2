#include "geometry/ply_io.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

namespace ius::geometry {

static_assert(std::endian::native == std::endian::little,
              "binary PLY I/O assumes a little-endian host");

std::optional<std::string> writePly(const TriangleMesh& mesh, const std::string& path,
                                    PlyFormat format) {
  std::ofstream out(path, std::ios::binary);
  if (!out) return "cannot open '" + path + "' for writing";
  out << "ply\n"
      << (format == PlyFormat::kAscii ? "format ascii 1.0\n" : "format binary_little_endian 1.0\n")
      << "comment ius-robot triangle mesh, metres\n"
      << "element vertex " << mesh.vertices.size() << "\n"
      << "property double x\nproperty double y\nproperty double z\n"
      << "element face " << mesh.triangles.size() << "\n"
      << "property list uchar int vertex_indices\n"
      << "end_header\n";
  if (format == PlyFormat::kAscii) {
    out.precision(17);
    for (const auto& v : mesh.vertices) out << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    for (const auto& t : mesh.triangles) out << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
  } else {
    for (const auto& v : mesh.vertices) {
      const double xyz[3] = {v.x(), v.y(), v.z()};
      out.write(reinterpret_cast<const char*>(xyz), sizeof(xyz));
    }
    for (const auto& t : mesh.triangles) {
      const std::uint8_t count = 3;
      const std::int32_t indices[3] = {t[0], t[1], t[2]};
      out.write(reinterpret_cast<const char*>(&count), 1);
      out.write(reinterpret_cast<const char*>(indices), sizeof(indices));
    }
  }
  out.flush();
  if (!out) return "write to '" + path + "' failed";
  return std::nullopt;
}

namespace {

enum class ScalarType { kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

std::optional<ScalarType> parseScalarType(const std::string& name) {
  if (name == "char" || name == "int8") return ScalarType::kInt8;
  if (name == "uchar" || name == "uint8") return ScalarType::kUint8;
  if (name == "short" || name == "int16") return ScalarType::kInt16;
  if (name == "ushort" || name == "uint16") return ScalarType::kUint16;
  if (name == "int" || name == "int32") return ScalarType::kInt32;
  if (name == "uint" || name == "uint32") return ScalarType::kUint32;
  if (name == "float" || name == "float32") return ScalarType::kFloat32;
  if (name == "double" || name == "float64") return ScalarType::kFloat64;
  return std::nullopt;
}

std::size_t scalarSize(ScalarType type) {
  switch (type) {
    case ScalarType::kInt8:
    case ScalarType::kUint8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUint16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUint32:
    case ScalarType::kFloat32:
      return 4;
    case ScalarType::kFloat64:
      return 8;
  }
  return 0;
}

double decodeScalar(ScalarType type, const unsigned char* bytes) {
  switch (type) {
    case ScalarType::kInt8: {
      std::int8_t v;
      std::memcpy(&v, bytes, 1);
      return v;
    }
    case ScalarType::kUint8:
      return bytes[0];
    case ScalarType::kInt16: {
      std::int16_t v;
      std::memcpy(&v, bytes, 2);
      return v;
    }
    case ScalarType::kUint16: {
      std::uint16_t v;
      std::memcpy(&v, bytes, 2);
      return v;
    }
    case ScalarType::kInt32: {
      std::int32_t v;
      std::memcpy(&v, bytes, 4);
      return v;
    }
    case ScalarType::kUint32: {
      std::uint32_t v;
      std::memcpy(&v, bytes, 4);
      return v;
    }
    case ScalarType::kFloat32: {
      float v;
      std::memcpy(&v, bytes, 4);
      return v;
    }
    case ScalarType::kFloat64: {
      double v;
      std::memcpy(&v, bytes, 8);
      return v;
    }
  }
  return 0.0;
}

struct Property {
  std::string name;
  bool is_list = false;
  ScalarType count_type = ScalarType::kUint8;
  ScalarType value_type = ScalarType::kFloat32;
};

struct Element {
  std::string name;
  std::size_t count = 0;
  std::vector<Property> properties;
};

// Reads one scalar of `type`, from text tokens or raw bytes.
class ValueReader {
 public:
  ValueReader(std::istream& in, bool binary) : in_(in), binary_(binary) {}
  bool read(ScalarType type, double& value) {
    if (binary_) {
      unsigned char bytes[8];
      const std::size_t size = scalarSize(type);
      if (!in_.read(reinterpret_cast<char*>(bytes), static_cast<std::streamsize>(size))) {
        return false;
      }
      value = decodeScalar(type, bytes);
      return true;
    }
    return static_cast<bool>(in_ >> value);
  }

 private:
  std::istream& in_;
  bool binary_;
};

}  // namespace

std::optional<std::string> readPly(const std::string& path, TriangleMesh& mesh,
                                   const MeshLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open '" + path + "' for reading";
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) {
    return "'" + path + "' is not a PLY file (first line '" + line + "')";
  }
  bool binary = false;
  bool have_format = false;
  std::vector<Element> elements;
  int line_number = 1;
  while (true) {
    if (!std::getline(in, line)) return "'" + path + "': header ends before end_header";
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string keyword;
    words >> keyword;
    const std::string where = "'" + path + "' header line " + std::to_string(line_number);
    if (keyword == "end_header") break;
    if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
    if (keyword == "format") {
      std::string format;
      words >> format;
      if (format == "ascii") {
        binary = false;
      } else if (format == "binary_little_endian") {
        binary = true;
      } else {
        return where + ": format '" + format + "' is not supported";
      }
      have_format = true;
    } else if (keyword == "element") {
      Element element;
      long long count = -1;
      words >> element.name >> count;
      if (count < 0) return where + ": element '" + element.name + "' has a bad count";
      element.count = static_cast<std::size_t>(count);
      elements.push_back(element);
    } else if (keyword == "property") {
      if (elements.empty()) return where + ": property before any element";
      Property property;
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, value_type;
        words >> count_type >> value_type >> property.name;
        const auto ct = parseScalarType(count_type);
        const auto vt = parseScalarType(value_type);
        if (!ct || !vt)
          return where + ": unknown list type '" + count_type + " " + value_type + "'";
        property.is_list = true;
        property.count_type = *ct;
        property.value_type = *vt;
      } else {
        words >> property.name;
        const auto vt = parseScalarType(type);
        if (!vt) return where + ": unknown property type '" + type + "'";
        property.value_type = *vt;
      }
      elements.back().properties.push_back(property);
    } else {
      return where + ": unknown keyword '" + keyword + "'";
    }
  }
  if (!have_format) return "'" + path + "': header has no format line";

  TriangleMesh result;
  ValueReader reader(in, binary);
  bool have_vertices = false;
  for (const Element& element : elements) {
    const std::string where = "'" + path + "' element " + element.name;
    const bool is_vertex = element.name == "vertex";
    const bool is_face = element.name == "face";
    if (is_vertex) {
      if (element.count > limits.max_vertices) {
        return where + ": " + std::to_string(element.count) + " vertices over capacity " +
               std::to_string(limits.max_vertices);
      }
      result.vertices.resize(element.count, Eigen::Vector3d::Zero());
      have_vertices = true;
    }
    if (is_face && element.count > limits.max_triangles) {
      return where + ": " + std::to_string(element.count) + " faces over capacity " +
             std::to_string(limits.max_triangles);
    }
    int axis_of[3] = {-1, -1, -1};
    int index_property = -1;
    for (std::size_t k = 0; k < element.properties.size(); ++k) {
      const Property& p = element.properties[k];
      if (is_vertex && !p.is_list) {
        if (p.name == "x") axis_of[0] = static_cast<int>(k);
        if (p.name == "y") axis_of[1] = static_cast<int>(k);
        if (p.name == "z") axis_of[2] = static_cast<int>(k);
      }
      if (is_face && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index")) {
        index_property = static_cast<int>(k);
      }
    }
    if (is_vertex && (axis_of[0] < 0 || axis_of[1] < 0 || axis_of[2] < 0)) {
      return where + ": needs properties x, y and z";
    }
    if (is_face && index_property < 0) return where + ": needs a list property vertex_indices";
    std::vector<int> polygon;
    for (std::size_t i = 0; i < element.count; ++i) {
      for (std::size_t k = 0; k < element.properties.size(); ++k) {
        const Property& p = element.properties[k];
        const std::string item = where + "[" + std::to_string(i) + "]." + p.name;
        if (p.is_list) {
          double count_value = 0;
          if (!reader.read(p.count_type, count_value)) return item + ": unexpected end of data";
          // NaN fails every comparison: the check is written to hold only for a real count.
          if (!(count_value >= 0 && count_value <= 255 && count_value == std::floor(count_value))) {
            return item + ": list length " + std::to_string(count_value) + " is invalid";
          }
          const int count = static_cast<int>(count_value);
          polygon.clear();
          for (int j = 0; j < count; ++j) {
            double value = 0;
            if (!reader.read(p.value_type, value)) return item + ": unexpected end of data";
            // An index must be a whole number an int holds (a cast of anything else is undefined).
            if (!(value >= 0 && value <= 2147483647.0 && value == std::floor(value))) {
              return item + "[" + std::to_string(j) + "] = " + std::to_string(value) +
                     " is not a vertex index";
            }
            polygon.push_back(static_cast<int>(value));
          }
          if (is_face && static_cast<int>(k) == index_property) {
            if (count < 3) return item + ": polygon has " + std::to_string(count) + " vertices";
            for (int j = 1; j + 1 < count; ++j) {
              result.triangles.emplace_back(polygon[0], polygon[static_cast<std::size_t>(j)],
                                            polygon[static_cast<std::size_t>(j + 1)]);
            }
          }
        } else {
          double value = 0;
          if (!reader.read(p.value_type, value)) return item + ": unexpected end of data";
          for (int axis = 0; axis < 3; ++axis) {
            if (is_vertex && axis_of[axis] == static_cast<int>(k)) result.vertices[i][axis] = value;
          }
        }
      }
    }
  }
  if (!have_vertices) return "'" + path + "': no vertex element";
  if (auto error = validateMesh(result, limits)) return "'" + path + "': " + *error;
  mesh = std::move(result);
  return std::nullopt;
}

}  // namespace ius::geometry
