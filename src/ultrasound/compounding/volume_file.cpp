#include "ultrasound/compounding/volume_file.hpp"

#include <charconv>
#include <fstream>
#include <sstream>
#include <string>

namespace ius::ultrasound {
namespace {

constexpr double kMmPerM = 1000.0;

std::string number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

void writeFile(const std::filesystem::path& path, const std::string& header,
               const CompoundedVolume& volume, VolumeLayer layer) {
  if (volume.values.size() != volume.grid.count() || volume.state.size() != volume.grid.count()) {
    throw VolumeFileError("volume file " + path.string() + ": the volume holds " +
                          std::to_string(volume.values.size()) + " values for a grid of " +
                          std::to_string(volume.grid.count()) + " voxels");
  }
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out)
    throw VolumeFileError("volume file " + path.string() + ": cannot be opened for writing");
  out.write(header.data(), static_cast<std::streamsize>(header.size()));
  const char* data = layer == VolumeLayer::kValues
                         ? reinterpret_cast<const char*>(volume.values.data())
                         : reinterpret_cast<const char*>(volume.state.data());
  out.write(data, static_cast<std::streamsize>(volume.grid.count()));
  if (!out) throw VolumeFileError("volume file " + path.string() + ": write failed");
}

}  // namespace

void writeVolumeNrrd(const std::filesystem::path& path, const CompoundedVolume& volume,
                     VolumeLayer layer) {
  const VolumeGrid& grid = volume.grid;
  const std::string s = number(grid.spacing_m * kMmPerM);
  const Eigen::Vector3d origin = grid.origin_m * kMmPerM;
  std::ostringstream header;
  header << "NRRD0004\n"
         << "# compounded ultrasound volume, robot base frame in mm\n"
         << "type: uint8\n"
         << "dimension: 3\n"
         << "space: right-anterior-superior\n"
         << "sizes: " << grid.size.x() << " " << grid.size.y() << " " << grid.size.z() << "\n"
         << "space directions: (" << s << ",0,0) (0," << s << ",0) (0,0," << s << ")\n"
         << "kinds: domain domain domain\n"
         << "encoding: raw\n"
         << "space origin: (" << number(origin.x()) << "," << number(origin.y()) << ","
         << number(origin.z()) << ")\n"
         << "space units: \"mm\" \"mm\" \"mm\"\n"
         << "\n";
  writeFile(path, header.str(), volume, layer);
}

void writeVolumeMha(const std::filesystem::path& path, const CompoundedVolume& volume,
                    VolumeLayer layer) {
  const VolumeGrid& grid = volume.grid;
  const std::string s = number(grid.spacing_m * kMmPerM);
  const Eigen::Vector3d origin = grid.origin_m * kMmPerM;
  std::ostringstream header;
  // LPS = diag(-1, -1, 1) RAS: voxel (i, j, k) at LPS origin + D (i s, j s, k s).
  header << "ObjectType = Image\n"
         << "NDims = 3\n"
         << "BinaryData = True\n"
         << "BinaryDataByteOrderMSB = False\n"
         << "CompressedData = False\n"
         << "TransformMatrix = -1 0 0 0 -1 0 0 0 1\n"
         << "Offset = " << number(-origin.x()) << " " << number(-origin.y()) << " "
         << number(origin.z()) << "\n"
         << "CenterOfRotation = 0 0 0\n"
         << "ElementSpacing = " << s << " " << s << " " << s << "\n"
         << "DimSize = " << grid.size.x() << " " << grid.size.y() << " " << grid.size.z() << "\n"
         << "ElementType = MET_UCHAR\n"
         << "ElementDataFile = LOCAL\n";
  writeFile(path, header.str(), volume, layer);
}

}  // namespace ius::ultrasound
