// PLUS / Slicer sequence files: what is written reads back (pixels, timestamps, poses, F/T,
// rho, status), the header holds the fields PLUS and Slicer look for, and bad files are errors
// naming the field.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "sequence_fixture.hpp"
#include "ultrasound/recording/sequence_file.hpp"

using namespace ius::ultrasound;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "ius_us_recording_test";
  fs::create_directories(dir);
  return dir / name;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

}  // namespace

TEST_CASE("Sequence mha round trip keeps pixels timestamps poses wrench and rho") {
  const std::vector<RecordedFrame> written = test::sampleSweep();
  const fs::path path = scratch("round_trip.mha");
  writeSequenceMha(path, written);
  const std::vector<RecordedFrame> read = readSequenceMha(path);
  REQUIRE(read.size() == written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    const TrackedUsFrame& a = written[i].frame;
    const TrackedUsFrame& b = read[i].frame;
    REQUIRE(b.image.width == a.image.width);
    REQUIRE(b.image.height == a.image.height);
    REQUIRE(b.image.pixels == a.image.pixels);
    REQUIRE(b.image.spacing_x_m == Approx(a.image.spacing_x_m).epsilon(1e-15));
    REQUIRE(b.image.spacing_y_m == Approx(a.image.spacing_y_m).epsilon(1e-15));
    REQUIRE(b.timestamp_s == a.timestamp_s);  // shortest round-trip printing: exact
    REQUIRE(b.pose_valid == a.pose_valid);
    REQUIRE((b.base_T_image.matrix() - a.base_T_image.matrix()).cwiseAbs().maxCoeff() < 1e-14);
    REQUIRE(read[i].wrench == written[i].wrench);
    REQUIRE(read[i].rho == written[i].rho);
  }
}

TEST_CASE("Sequence mha header follows the PLUS convention") {
  const std::vector<RecordedFrame> frames = test::sampleSweep(37, 23, 5);
  const fs::path path = scratch("header.mha");
  writeSequenceMha(path, frames);
  const std::string text = slurp(path);
  for (const char* line :
       {"ObjectType = Image\n", "NDims = 3\n", "DimSize = 37 23 5\n", "ElementType = MET_UCHAR\n",
        "ElementSpacing = 1 1 1\n", "UltrasoundImageOrientation = MF\n",
        "UltrasoundImageType = BRIGHTNESS\n", "Seq_Frame0000_ImageStatus = OK\n",
        "Seq_Frame0002_ImageStatus = INVALID\n",
        "Seq_Frame0002_ImageToReferenceTransformStatus = INVALID\n",
        "Seq_Frame0004_Timestamp = ", "Seq_Frame0001_ForceTorque = ", "Seq_Frame0001_Rho = "}) {
    INFO(line);
    REQUIRE(text.find(line) != std::string::npos);
  }
  // ElementDataFile ends the header; the pixels follow it exactly.
  const std::string tail = "ElementDataFile = LOCAL\n";
  const std::size_t data = text.find(tail) + tail.size();
  REQUIRE(text.size() - data == 37u * 23u * 5u);
  // The transform is in pixels -> mm: the first column has the spacing's length in mm.
  const std::size_t at = text.find("Seq_Frame0000_ImageToReferenceTransform = ");
  std::istringstream numbers(text.substr(at + 42, 400));
  double m[16];
  for (double& x : m) numbers >> x;
  const Eigen::Matrix4d matrix = Eigen::Map<Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(m);
  REQUIRE(matrix.block<3, 1>(0, 0).norm() == Approx(0.1484375));
  REQUIRE((matrix.block<3, 1>(0, 3) - frames[0].frame.base_T_image.translation() * 1e3).norm() <
          1e-12);
  REQUIRE(matrix.row(3) == Eigen::RowVector4d(0, 0, 0, 1));
}

TEST_CASE("Sequence mha writer rejects frames of another size naming the frame") {
  std::vector<RecordedFrame> frames = test::sampleSweep(8, 4, 3);
  frames[2].frame.image = test::sampleSweep(9, 4, 1)[0].frame.image;
  REQUIRE_THROWS_WITH(writeSequenceMha(scratch("bad.mha"), frames), Catch::Contains("frame 2"));
  REQUIRE_THROWS_WITH(writeSequenceMha(scratch("bad.mha"), {}), Catch::Contains("no frames"));
}

TEST_CASE("Sequence mha reader names the bad field") {
  const fs::path path = scratch("edit.mha");
  writeSequenceMha(path, test::sampleSweep(8, 4, 3));
  const std::string good = slurp(path);
  const auto rewrite = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    text.replace(text.find(from), from.size(), to);
    std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
  };
  rewrite("ElementType = MET_UCHAR", "ElementType = MET_SHORT");
  REQUIRE_THROWS_WITH(readSequenceMha(path), Catch::Contains("ElementType = 'MET_SHORT'"));
  rewrite("Seq_Frame0001_Timestamp =", "Seq_Frame0001_Timestamp = x");
  REQUIRE_THROWS_WITH(readSequenceMha(path), Catch::Contains("Seq_Frame0001_Timestamp"));
  rewrite("Seq_Frame0001_ImageToReferenceTransform =", "Seq_Frame0001_Dropped =");
  REQUIRE_THROWS_WITH(readSequenceMha(path),
                      Catch::Contains("missing field Seq_Frame0001_ImageToReferenceTransform"));
  rewrite("DimSize = 8 4 3", "DimSize = 8 4 30");
  REQUIRE_THROWS_WITH(readSequenceMha(path), Catch::Contains("pixel data has 96 bytes"));
}
