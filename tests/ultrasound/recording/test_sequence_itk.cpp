// An independent reader: ITK's MetaImageIO (Debian libinsighttoolkit5-dev) reads our sequence
// file as the W x H x N volume it is, with the same pixels, and hands back the per-frame PLUS
// fields (transform, timestamp, status, F/T) as the strings we wrote.
#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>

#include <itkImage.h>
#include <itkImageFileReader.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>

#include "sequence_fixture.hpp"
#include "ultrasound/recording/sequence_file.hpp"

using namespace ius::ultrasound;
namespace fs = std::filesystem;

namespace {

std::vector<double> parseNumbers(const std::string& text) {
  std::istringstream in(text);
  std::vector<double> out;
  double x;
  while (in >> x) out.push_back(x);
  return out;
}

}  // namespace

TEST_CASE("ITK reads the sequence mha with our pixels and PLUS fields") {
  const std::vector<RecordedFrame> frames = test::sampleSweep(37, 23, 5);
  const fs::path dir = fs::temp_directory_path() / "ius_us_recording_test";
  fs::create_directories(dir);
  const fs::path path = dir / "itk_sequence.mha";
  writeSequenceMha(path, frames);

  using Image = itk::Image<unsigned char, 3>;
  auto io = itk::MetaImageIO::New();
  auto reader = itk::ImageFileReader<Image>::New();
  reader->SetImageIO(io);
  reader->SetFileName(path.string());
  REQUIRE_NOTHROW(reader->Update());
  const Image* image = reader->GetOutput();
  const auto size = image->GetLargestPossibleRegion().GetSize();
  REQUIRE(size[0] == 37);
  REQUIRE(size[1] == 23);
  REQUIRE(size[2] == 5);
  for (int n = 0; n < 5; ++n) {
    for (int v = 0; v < 23; v += 5) {
      for (int u = 0; u < 37; u += 3) {
        const Image::IndexType index{{u, v, n}};
        REQUIRE(image->GetPixel(index) == frames[n].frame.image.at(u, v));
      }
    }
  }

  const itk::MetaDataDictionary& dictionary = io->GetMetaDataDictionary();
  const auto field = [&](const std::string& key) {
    std::string value;
    INFO(key);
    REQUIRE(itk::ExposeMetaData<std::string>(dictionary, key, value));
    return value;
  };
  REQUIRE(field("UltrasoundImageOrientation") == "MF");
  REQUIRE(field("UltrasoundImageType") == "BRIGHTNESS");
  REQUIRE(field("Seq_Frame0002_ImageStatus") == "INVALID");
  REQUIRE(field("Seq_Frame0003_ImageStatus") == "OK");
  REQUIRE(parseNumbers(field("Seq_Frame0004_Timestamp"))[0] ==
          Approx(frames[4].frame.timestamp_s).epsilon(1e-15));
  const std::vector<double> m = parseNumbers(field("Seq_Frame0001_ImageToReferenceTransform"));
  REQUIRE(m.size() == 16);
  // Pixel (u, v) through ITK's copy of the transform lands where base_T_image puts it (in mm).
  const Eigen::Matrix4d image_to_reference =
      Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(m.data());
  const UsImage& geometry = frames[1].frame.image;
  const Eigen::Vector4d pixel(20, 11, 0, 1);
  const Eigen::Vector3d expected_mm =
      1e3 * (frames[1].frame.base_T_image *
             Eigen::Vector3d(20 * geometry.spacing_x_m, 11 * geometry.spacing_y_m, 0));
  REQUIRE((image_to_reference * pixel).head<3>().isApprox(expected_mm, 1e-12));
  const std::vector<double> wrench = parseNumbers(field("Seq_Frame0003_ForceTorque"));
  REQUIRE(wrench.size() == 6);
  REQUIRE(wrench[1] == Approx(-1.0 / 3.0).epsilon(1e-15));
  REQUIRE(parseNumbers(field("Seq_Frame0003_Rho")).size() == 4);
}
