#pragma once
// Compounded volumes as files 3D Slicer, ITK and teem read:
//   - .nrrd (NRRD0004, raw uint8): space right-anterior-superior, so Slicer (RAS) shows the
//     volume in robot-base coordinates, in millimetres like the sequence files; the origin is
//     the centre of voxel (0, 0, 0);
//   - .mha (MetaImage, MET_UCHAR): ITK's convention is LPS, so Offset and TransformMatrix flip
//     x and y (Slicer then shows the same RAS = base coordinates as for the .nrrd).
// An optional second file of the same kind holds the voxel states (0 empty, 1 observed,
// 2 hole-filled). Errors (VolumeFileError) name the file.
#include <filesystem>
#include <stdexcept>

#include "ultrasound/compounding/volume_compounder.hpp"

namespace ius::ultrasound {

struct VolumeFileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class VolumeLayer { kValues, kState };

void writeVolumeNrrd(const std::filesystem::path& path, const CompoundedVolume& volume,
                     VolumeLayer layer = VolumeLayer::kValues);
void writeVolumeMha(const std::filesystem::path& path, const CompoundedVolume& volume,
                    VolumeLayer layer = VolumeLayer::kValues);

}  // namespace ius::ultrasound
