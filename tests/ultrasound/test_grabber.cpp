// The frame grabber of a real machine's video output, without a device: the rtbox board's
// grabber section, a synthetic YUYV screen (a simulated B-mode frame inside the machine's UI)
// through the camera driver's V4L2 decoder, crop and spacing, a recorded folder of frames, and
// the errors for a crop that does not fit and a device that is not there.
#include <filesystem>

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/camera/v4l2_format.hpp"
#include "ultrasound/bmode/bmode_simulator.hpp"
#include "ultrasound/grabber/us_grabber.hpp"
#include "us_test_support.hpp"

namespace {

using namespace ius;
using Catch::Matchers::Contains;

const board::Board& rtbox() {
  static const board::Board board = board::loadBoard(ustest::fs::path(IUS_BOARDS_DIR) / "rtbox");
  return board;
}

// The machine's screen: mid-grey UI with a white text bar, the B-mode image in the crop.
cv::Mat machineScreen(const board::UsGrabber& g, const cv::Mat& bmode) {
  cv::Mat screen(g.height, g.width, CV_8UC1, cv::Scalar(60));
  screen(cv::Rect(0, 0, g.width, 40)).setTo(255);
  cv::Mat scaled;
  cv::resize(bmode, scaled, cv::Size(g.crop_width, g.crop_height), 0, 0, cv::INTER_NEAREST);
  scaled.copyTo(screen(cv::Rect(g.crop_x, g.crop_y, g.crop_width, g.crop_height)));
  return screen;
}

cv::Mat simulatedBmode() {
  const ultrasound::Phantom phantom = ultrasound::Phantom::fromBoard(ustest::simBoard());
  ultrasound::BmodeSimulator sim(*ustest::simBoard().ultrasound, phantom);
  ultrasound::UsImage image;
  sim.render(ustest::probeOnSurface(phantom, 0.036, 0.0), {}, image);
  return cv::Mat(image.height, image.width, CV_8U, image.pixels.data()).clone();
}

TEST_CASE("the rtbox board names the grabber's device crop and spacing") {
  REQUIRE(rtbox().ultrasound);
  const board::Ultrasound& us = *rtbox().ultrasound;
  CHECK(us.source == "v4l2");
  REQUIRE(us.grabber);
  const board::UsGrabber& g = *us.grabber;
  const camera::V4l2Options options = ultrasound::v4l2Options(g);
  CHECK(options.device == g.device);
  CHECK(options.width == 1920);
  CHECK(options.height == 1080);
  REQUIRE(options.formats.size() == 1);
  CHECK(options.formats[0] == camera::PixelFormat::kYuyv);
  // The crop spans the probe's aperture and depth at the board's spacing.
  CHECK(g.crop_width * g.spacing_x_m == Approx(us.probe.aperture_m).epsilon(0.01));
  CHECK(g.crop_height * g.spacing_y_m == Approx(us.probe.depth_m).epsilon(0.01));
}

TEST_CASE("a YUYV screen through the V4L2 decoder is cropped to the B-mode region") {
  const board::UsGrabber& g = *rtbox().ultrasound->grabber;
  const cv::Mat bmode = simulatedBmode();
  const cv::Mat screen = machineScreen(g, bmode);
  // YUYV as the capture device sends it: BT.601 limited-range luma, neutral chroma.
  std::vector<std::uint8_t> yuyv(static_cast<std::size_t>(g.width) * g.height * 2);
  for (int v = 0; v < g.height; ++v) {
    for (int u = 0; u < g.width; ++u) {
      const std::size_t k = (static_cast<std::size_t>(v) * g.width + u) * 2;
      yuyv[k] = static_cast<std::uint8_t>(
          16 + std::lround(screen.at<std::uint8_t>(v, u) * 219.0 / 255.0));
      yuyv[k + 1] = 128;
    }
  }
  camera::ImageFormat format;
  format.fourcc = camera::fourcc(camera::PixelFormat::kYuyv);
  format.width = g.width;
  format.height = g.height;
  format.bytes_per_line = static_cast<std::uint32_t>(g.width * 2);
  format.size_image = static_cast<std::uint32_t>(yuyv.size());
  const cv::Mat decoded = camera::decodeFrame(format, yuyv.data(), yuyv.size());
  const ultrasound::UsImage image = ultrasound::cropToUsImage(decoded, g);
  CHECK(image.width == g.crop_width);
  CHECK(image.height == g.crop_height);
  CHECK(image.spacing_x_m == g.spacing_x_m);
  CHECK(image.spacing_y_m == g.spacing_y_m);
  int worst = 0;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      worst = std::max(
          worst, std::abs(image.at(u, v) - screen.at<std::uint8_t>(v + g.crop_y, u + g.crop_x)));
    }
  }
  CHECK(worst <= 2);  // the limited-range round trip
  // Nothing of the UI inside: the crop is exactly the B-mode region.
  cv::Mat expected;
  cv::resize(bmode, expected, cv::Size(g.crop_width, g.crop_height), 0, 0, cv::INTER_NEAREST);
  CHECK(static_cast<int>(image.at(0, 0)) == Approx(expected.at<std::uint8_t>(0, 0)).margin(2));
}

TEST_CASE("a recorded folder of screens replays as timed B-mode frames") {
  const board::UsGrabber& g = *rtbox().ultrasound->grabber;
  const ustest::fs::path folder =
      ustest::fs::temp_directory_path() / ("ius_us_grab_" + std::to_string(getpid()));
  ustest::fs::remove_all(folder);
  ustest::fs::create_directories(folder);
  const cv::Mat bmode = simulatedBmode();
  for (int k = 0; k < 3; ++k) {
    cv::Mat screen = machineScreen(g, bmode + cv::Scalar(10 * k));
    cv::Mat colour;
    cv::cvtColor(screen, colour, cv::COLOR_GRAY2BGR);
    REQUIRE(cv::imwrite((folder / ("frame_" + std::to_string(k) + ".png")).string(), colour));
  }
  ultrasound::UsGrabber grabber(g, std::make_unique<ultrasound::RecordedFrameSource>(folder, 30.0));
  for (int k = 0; k < 3; ++k) {
    const auto frame = grabber.read(100);
    REQUIRE(frame);
    CHECK(frame->sequence == static_cast<std::uint32_t>(k));
    CHECK(frame->timestamp_s == Approx(k / 30.0));
    CHECK(frame->image.width == g.crop_width);
    const cv::Mat expected = machineScreen(g, bmode + cv::Scalar(10 * k));
    CHECK(frame->image.at(100, 200) == expected.at<std::uint8_t>(200 + g.crop_y, 100 + g.crop_x));
  }
  CHECK_FALSE(grabber.read(100));
  ustest::fs::remove_all(folder);
}

TEST_CASE("grabber errors name the crop and the device") {
  const board::UsGrabber& g = *rtbox().ultrasound->grabber;
  const cv::Mat small(480, 640, CV_8UC3, cv::Scalar(0, 0, 0));
  CHECK_THROWS_WITH(ultrasound::cropToUsImage(small, g),
                    Contains("ultrasound.grabber.crop") && Contains("640x480 frame"));
  if (!ustest::fs::exists(g.device)) {
    CHECK_THROWS_WITH(ultrasound::UsGrabber::fromBoard(rtbox()), Contains(g.device));
  }
  CHECK_THROWS_WITH(ultrasound::UsGrabber::fromBoard(ustest::simBoard()),
                    Contains("ultrasound.grabber is missing"));
}

}  // namespace
