// Independent reader: ITK (Debian libinsighttoolkit5-dev) reads the compounded volume's .nrrd
// and .mha with our sizes, spacing, voxel positions (ITK's LPS = our RAS base frame with x and y
// negated) and values.
#include <catch2/catch.hpp>

#include <filesystem>

#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkMetaImageIO.h>
#include <itkNrrdImageIO.h>

#include "ultrasound/compounding/volume_file.hpp"

using namespace ius::ultrasound;
namespace fs = std::filesystem;

namespace {

CompoundedVolume sampleVolume() {
  CompoundedVolume volume;
  volume.grid.origin_m = Eigen::Vector3d(0.41, -0.0123, 0.0571);
  volume.grid.spacing_m = 0.3e-3;
  volume.grid.size = Eigen::Vector3i(7, 5, 3);
  for (std::size_t i = 0; i < volume.grid.count(); ++i) {
    volume.values.push_back(static_cast<std::uint8_t>(i * 37 % 251));
    volume.state.push_back(static_cast<VoxelState>(i % 3));
  }
  return volume;
}

void requireItkReads(const fs::path& path, const CompoundedVolume& volume, VolumeLayer layer) {
  using Image = itk::Image<unsigned char, 3>;
  auto reader = itk::ImageFileReader<Image>::New();
  // The IO by hand: a plain link registers no factories (ITK_USE_FILE would).
  if (path.extension() == ".nrrd") {
    reader->SetImageIO(itk::NrrdImageIO::New());
  } else {
    reader->SetImageIO(itk::MetaImageIO::New());
  }
  reader->SetFileName(path.string());
  REQUIRE_NOTHROW(reader->Update());
  const Image* image = reader->GetOutput();
  const auto size = image->GetLargestPossibleRegion().GetSize();
  REQUIRE(size[0] == 7);
  REQUIRE(size[1] == 5);
  REQUIRE(size[2] == 3);
  for (int axis = 0; axis < 3; ++axis) REQUIRE(image->GetSpacing()[axis] == Approx(0.3));
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 5; ++j) {
      for (int i = 0; i < 7; ++i) {
        const Image::IndexType index{{i, j, k}};
        Image::PointType lps;
        image->TransformIndexToPhysicalPoint(index, lps);
        const Eigen::Vector3d ras_m = Eigen::Vector3d(-lps[0], -lps[1], lps[2]) * 1e-3;
        REQUIRE((ras_m - volume.grid.centre(i, j, k)).norm() < 1e-12);
        const std::size_t at = volume.grid.index(i, j, k);
        const unsigned expected = layer == VolumeLayer::kValues
                                      ? volume.values[at]
                                      : static_cast<unsigned>(volume.state[at]);
        REQUIRE(image->GetPixel(index) == expected);
      }
    }
  }
}

}  // namespace

TEST_CASE("ITK reads the compounded nrrd and mha with our geometry and values") {
  const CompoundedVolume volume = sampleVolume();
  const fs::path dir = fs::temp_directory_path() / "ius_us_compounding_test";
  fs::create_directories(dir);
  writeVolumeNrrd(dir / "volume.nrrd", volume);
  writeVolumeMha(dir / "volume.mha", volume);
  writeVolumeNrrd(dir / "volume_state.nrrd", volume, VolumeLayer::kState);
  requireItkReads(dir / "volume.nrrd", volume, VolumeLayer::kValues);
  requireItkReads(dir / "volume.mha", volume, VolumeLayer::kValues);
  requireItkReads(dir / "volume_state.nrrd", volume, VolumeLayer::kState);
}
