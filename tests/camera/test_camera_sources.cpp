#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/camera/frame_codecs.hpp"
#include "drivers/camera/recorded_sequence.hpp"

using namespace ius;

TEST_CASE("YUYV decodes with BT.601 limited-range coefficients") {
  std::mt19937 rng(4);
  std::vector<std::uint8_t> buf(64 * 8 * 2);
  for (auto& b : buf) b = std::uint8_t(rng());
  const cv::Mat ours = camera::yuyvToBgr(buf.data(), buf.size(), 64, 8);
  double worst = 0;
  for (int v = 0; v < 8; ++v) {
    for (int u = 0; u < 64; ++u) {
      const std::uint8_t* px = &buf[(v * 64 + (u & ~1)) * 2];
      const double y = 1.164 * (px[(u & 1) * 2] - 16), cb = px[1] - 128.0, cr = px[3] - 128.0;
      const double ref[3] = {y + 2.017 * cb, y - 0.392 * cb - 0.813 * cr, y + 1.596 * cr};  // B G R
      for (int k = 0; k < 3; ++k) {
        worst =
            std::max(worst, std::abs(ours.at<cv::Vec3b>(v, u)[k] - std::clamp(ref[k], 0.0, 255.0)));
      }
    }
  }
  REQUIRE(worst <= 2.0);
  REQUIRE_THROWS_WITH(camera::yuyvToBgr(buf.data(), buf.size() - 2, 64, 8),
                      Catch::Contains("expected"));
}

TEST_CASE("Z16 is little-endian depth, MJPG decodes a JPEG") {
  const std::uint8_t z16[4] = {0x34, 0x12, 0xff, 0x00};
  const cv::Mat d = camera::z16ToDepth(z16, 4, 2, 1);
  REQUIRE(d.at<std::uint16_t>(0, 0) == 0x1234);
  REQUIRE(d.at<std::uint16_t>(0, 1) == 0x00ff);
  cv::Mat img(16, 16, CV_8UC3, cv::Scalar(10, 200, 90));
  std::vector<std::uint8_t> jpg;
  cv::imencode(".jpg", img, jpg);
  const cv::Mat back = camera::mjpegToBgr(jpg.data(), jpg.size());
  REQUIRE(cv::norm(back, img, cv::NORM_INF) <= 4);
  REQUIRE_THROWS(camera::mjpegToBgr(z16, 4));
}

TEST_CASE("Recorded sequence round trip: BGR grey and BGRA images with timestamps and poses") {
  const auto root = std::filesystem::temp_directory_path() / "ius_camera_sequence_test";
  std::filesystem::remove_all(root);
  std::vector<camera::RgbdFrame> frames;
  {
    camera::SequenceWriter writer(root);
    std::mt19937 rng(9);
    // BGR, grey (an IR stream) and BGRA: each reads back as the type it was written.
    const int types[3] = {CV_8UC3, CV_8UC1, CV_8UC4};
    for (int i = 0; i < 3; ++i) {
      camera::RgbdFrame f;
      f.color = cv::Mat(12, 16, types[i]);
      cv::randu(f.color, 0, 255);
      f.depth = cv::Mat(12, 16, CV_16U);
      cv::randu(f.depth, 0, 3000);
      f.timestamp_s = 100.0 + i / 30.0;
      f.base_T_camera = Eigen::Translation3d(0.1 * i, 0.2, 0.3) *
                        Eigen::AngleAxisd(0.3 * i + 0.1, Eigen::Vector3d(1, 2, 3).normalized());
      writer.write(f);
      frames.push_back(f);
    }
  }
  const camera::SequenceReader reader(root);
  REQUIRE(reader.size() == 3);
  for (size_t i = 0; i < 3; ++i) {
    const camera::RgbdFrame f = reader.frame(i);
    REQUIRE(f.color.type() == frames[i].color.type());
    REQUIRE(cv::norm(f.color, frames[i].color, cv::NORM_INF) == 0);
    REQUIRE(cv::norm(f.depth, frames[i].depth, cv::NORM_INF) == 0);
    REQUIRE(f.timestamp_s == Approx(frames[i].timestamp_s).margin(1e-6));
    REQUIRE((f.base_T_camera.matrix() - frames[i].base_T_camera.matrix()).norm() < 1e-8);
  }
  REQUIRE_THROWS(reader.frame(3));
  std::filesystem::remove_all(root);
  REQUIRE_THROWS_WITH(camera::SequenceReader(root), Catch::Contains("cannot open"));
}

TEST_CASE("The camera drivers include nothing from perception") {
  // The sensors' frame type lives in drivers/camera; the drivers sit below perception.
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(IUS_SOURCE_DIR) + "/src/drivers/camera")) {
    std::ifstream in(entry.path());
    std::string line;
    while (std::getline(in, line)) {
      INFO(entry.path().string() << ": " << line);
      REQUIRE(line.find("perception/") == std::string::npos);
    }
  }
}
