#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <random>

#include <linux/videodev2.h>

#include "drivers/camera/frame_codecs.hpp"
#include "drivers/camera/v4l2_capture.hpp"
#include "drivers/camera/v4l2_format.hpp"

using namespace ius::camera;

TEST_CASE("V4L2: a missing device fails at open, naming the device") {
  V4l2Options o;
  o.device = "/dev/video-ius-does-not-exist";
  REQUIRE_THROWS_AS(V4l2Capture(o), V4l2Error);
  REQUIRE_THROWS_WITH(V4l2Capture(o), Catch::Contains("/dev/video-ius-does-not-exist: open: ") &&
                                          Catch::Contains("No such file"));
}

TEST_CASE("V4L2: a node that is not a video device fails at VIDIOC_QUERYCAP") {
  V4l2Options o;
  o.device = "/dev/null";
  REQUIRE_THROWS_WITH(V4l2Capture(o), Catch::Contains("/dev/null: VIDIOC_QUERYCAP: "));
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("ius_v4l2_plain_" + std::to_string(::getpid()));
  std::ofstream(file) << "not a camera";
  o.device = file.string();
  REQUIRE_THROWS_WITH(V4l2Capture(o), Catch::Contains(file.string() + ": VIDIOC_QUERYCAP: "));
  std::filesystem::remove(file);
  o.buffers = 1;
  REQUIRE_THROWS_WITH(V4l2Capture(o), Catch::Contains("buffers = 1"));
}

TEST_CASE("V4L2 fourcc codes match the kernel header") {
  REQUIRE(fourcc(PixelFormat::kYuyv) == V4L2_PIX_FMT_YUYV);
  REQUIRE(fourcc(PixelFormat::kMjpg) == V4L2_PIX_FMT_MJPEG);
  REQUIRE(fourcc(PixelFormat::kZ16) == V4L2_PIX_FMT_Z16);
  REQUIRE(fourccName(V4L2_PIX_FMT_Z16) == "Z16");
  REQUIRE(fourccName(V4L2_PIX_FMT_YUYV) == "YUYV");
  REQUIRE(fourccName(V4L2_PIX_FMT_RGB24) == "RGB3");
  REQUIRE(fourccName(0x01020304u) == "\\x04\\x03\\x02\\x01");
  REQUIRE(pixelFormatFromFourcc(V4L2_PIX_FMT_MJPEG) == PixelFormat::kMjpg);
  REQUIRE_FALSE(pixelFormatFromFourcc(V4L2_PIX_FMT_RGB24));
  REQUIRE(parsePixelFormat("Z16") == PixelFormat::kZ16);
  REQUIRE_THROWS_WITH(parsePixelFormat("NV12"), Catch::Contains("'NV12'"));
}

TEST_CASE("V4L2 format choice follows the preference among what the device offers") {
  const std::vector<PixelFormat> colour = {PixelFormat::kYuyv, PixelFormat::kMjpg};
  REQUIRE(chooseFormat({V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_YUYV}, colour) == PixelFormat::kYuyv);
  REQUIRE(chooseFormat({V4L2_PIX_FMT_RGB24, V4L2_PIX_FMT_MJPEG}, colour) == PixelFormat::kMjpg);
  REQUIRE(chooseFormat({V4L2_PIX_FMT_Z16, V4L2_PIX_FMT_YUYV}, {PixelFormat::kZ16}) ==
          PixelFormat::kZ16);
  std::string why;
  REQUIRE_FALSE(chooseFormat({V4L2_PIX_FMT_Z16, V4L2_PIX_FMT_GREY}, colour, &why));
  REQUIRE(why == "pixel format: wanted one of [YUYV, MJPG], device offers [Z16, GREY]");
  REQUIRE_FALSE(chooseFormat({}, colour, &why));
  REQUIRE_THAT(why, Catch::Contains("offers [nothing]"));
}

TEST_CASE("V4L2 negotiated format: adjustments by the driver are caught, naming the field") {
  const ImageFormat want{V4L2_PIX_FMT_Z16, 640, 480, 0, 0};
  ImageFormat got{V4L2_PIX_FMT_Z16, 640, 480, 1280, 1280 * 480};
  REQUIRE(checkNegotiatedFormat(want, got).empty());
  got.bytes_per_line = 1344;  // padded rows are fine when the image holds them
  got.size_image = 1344 * 480;
  REQUIRE(checkNegotiatedFormat(want, got).empty());
  got.size_image = 1280 * 480;
  REQUIRE(checkNegotiatedFormat(want, got) == "sizeimage = 614400, expected >= 645120");
  got = {V4L2_PIX_FMT_Z16, 1280, 720, 2560, 2560 * 720};
  REQUIRE(checkNegotiatedFormat(want, got) == "size = 1280x720, expected 640x480");
  got = {V4L2_PIX_FMT_YUYV, 640, 480, 1280, 1280 * 480};
  REQUIRE(checkNegotiatedFormat(want, got) == "pixelformat = YUYV, expected Z16");
  got = {V4L2_PIX_FMT_Z16, 640, 480, 640, 1280 * 480};
  REQUIRE(checkNegotiatedFormat(want, got) == "bytesperline = 640, expected >= 1280");
  // MJPG is compressed: no stride requirement.
  const ImageFormat mjpg{V4L2_PIX_FMT_MJPEG, 640, 480, 0, 100000};
  REQUIRE(checkNegotiatedFormat(mjpg, mjpg).empty());
}

TEST_CASE("V4L2 buffers decode with the driver's row stride") {
  std::mt19937 rng(9);
  const int w = 64, h = 12, stride = w * 2 + 24;
  std::vector<std::uint8_t> padded(std::size_t(stride) * h), packed(std::size_t(w) * 2 * h);
  for (auto& b : padded) b = std::uint8_t(rng());
  for (int v = 0; v < h; ++v)
    std::copy_n(padded.begin() + std::ptrdiff_t(v) * stride, w * 2,
                packed.begin() + std::ptrdiff_t(v) * w * 2);
  const ImageFormat z16{V4L2_PIX_FMT_Z16, w, h, std::uint32_t(stride), std::uint32_t(stride * h)};
  const cv::Mat depth = decodeFrame(z16, padded.data(), padded.size());
  REQUIRE(cv::norm(depth, z16ToDepth(packed.data(), packed.size(), w, h), cv::NORM_INF) == 0);
  const ImageFormat yuyv{V4L2_PIX_FMT_YUYV, w, h, std::uint32_t(stride), std::uint32_t(stride * h)};
  const cv::Mat bgr = decodeFrame(yuyv, padded.data(), padded.size());
  REQUIRE(cv::norm(bgr, yuyvToBgr(packed.data(), packed.size(), w, h), cv::NORM_INF) == 0);
  // The last row needs no padding; one byte less than that is a short buffer.
  const std::size_t minimum = std::size_t(stride) * (h - 1) + w * 2;
  REQUIRE_NOTHROW(decodeFrame(z16, padded.data(), minimum));
  REQUIRE_THROWS_WITH(decodeFrame(z16, padded.data(), minimum - 1),
                      Catch::Contains("Z16 buffer has " + std::to_string(minimum - 1) + " bytes"));
  const ImageFormat empty{V4L2_PIX_FMT_Z16, 0, 0, 0, 0};
  REQUIRE_THROWS_WITH(decodeFrame(empty, padded.data(), padded.size()),
                      Catch::Contains("Z16 format size 0x0 is not positive"));
  const ImageFormat grey{V4L2_PIX_FMT_GREY, w, h, std::uint32_t(w), std::uint32_t(w * h)};
  REQUIRE_THROWS_WITH(decodeFrame(grey, padded.data(), padded.size()),
                      Catch::Contains("GREY is not decodable"));
}
