#include "ultrasound/grabber/us_grabber.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/camera/v4l2_format.hpp"

namespace ius::ultrasound {

UsImage cropToUsImage(const cv::Mat& frame, const board::UsGrabber& g) {
  if (frame.cols < g.crop_x + g.crop_width || frame.rows < g.crop_y + g.crop_height) {
    throw std::invalid_argument(
        "ultrasound.grabber.crop = x " + std::to_string(g.crop_x) + " y " +
        std::to_string(g.crop_y) + " width " + std::to_string(g.crop_width) + " height " +
        std::to_string(g.crop_height) + ": does not fit the " + std::to_string(frame.cols) + "x" +
        std::to_string(frame.rows) + " frame");
  }
  const cv::Mat region = frame(cv::Rect(g.crop_x, g.crop_y, g.crop_width, g.crop_height));
  cv::Mat grey;
  if (region.type() == CV_8UC3) {
    cv::cvtColor(region, grey, cv::COLOR_BGR2GRAY);
  } else if (region.type() == CV_8UC1) {
    grey = region;
  } else {
    throw std::invalid_argument("cropToUsImage: frame type " + std::to_string(region.type()) +
                                " (expected 8-bit BGR or grey)");
  }
  UsImage image;
  image.width = g.crop_width;
  image.height = g.crop_height;
  image.spacing_x_m = g.spacing_x_m;
  image.spacing_y_m = g.spacing_y_m;
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height);
  for (int v = 0; v < image.height; ++v) {
    const std::uint8_t* row = grey.ptr<std::uint8_t>(v);
    std::copy(row, row + image.width,
              image.pixels.begin() + static_cast<std::ptrdiff_t>(v) * image.width);
  }
  return image;
}

camera::V4l2Options v4l2Options(const board::UsGrabber& g) {
  camera::V4l2Options options;
  options.device = g.device;
  options.width = g.width;
  options.height = g.height;
  options.formats = {camera::parsePixelFormat(g.pixel_format)};
  options.fps = g.fps;
  return options;
}

V4l2FrameSource::V4l2FrameSource(const board::UsGrabber& grabber)
    : capture_(v4l2Options(grabber)) {}

std::optional<camera::CapturedFrame> V4l2FrameSource::read(int timeout_ms) {
  return capture_.read(timeout_ms);
}

RecordedFrameSource::RecordedFrameSource(const std::filesystem::path& folder, double fps)
    : fps_(fps) {
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    if (entry.path().extension() == ".png") files_.push_back(entry.path());
  }
  std::sort(files_.begin(), files_.end());
  if (files_.empty()) {
    throw std::runtime_error(folder.string() + ": no recorded frames (expected *.png)");
  }
}

std::optional<camera::CapturedFrame> RecordedFrameSource::read(int /*timeout_ms*/) {
  if (next_ >= files_.size()) return std::nullopt;
  camera::CapturedFrame frame;
  frame.image = cv::imread(files_[next_].string(), cv::IMREAD_COLOR);
  if (frame.image.empty()) {
    throw std::runtime_error(files_[next_].string() + ": not a readable image");
  }
  frame.timestamp_s = static_cast<double>(next_) / fps_;
  frame.sequence = static_cast<std::uint32_t>(next_);
  ++next_;
  return frame;
}

UsGrabber::UsGrabber(const board::UsGrabber& grabber, std::unique_ptr<FrameSource> source)
    : grabber_(grabber), source_(std::move(source)) {}

UsGrabber UsGrabber::fromBoard(const board::Board& board) {
  if (!board.ultrasound || !board.ultrasound->grabber) {
    throw std::invalid_argument("board '" + board.name +
                                "': ultrasound.grabber is missing (expected the capture device)");
  }
  const board::UsGrabber& g = *board.ultrasound->grabber;
  return UsGrabber(g, std::make_unique<V4l2FrameSource>(g));
}

std::optional<GrabbedFrame> UsGrabber::read(int timeout_ms) {
  std::optional<camera::CapturedFrame> frame = source_->read(timeout_ms);
  if (!frame) return std::nullopt;
  GrabbedFrame grabbed;
  grabbed.image = cropToUsImage(frame->image, grabber_);
  grabbed.timestamp_s = frame->timestamp_s;
  grabbed.sequence = frame->sequence;
  return grabbed;
}

}  // namespace ius::ultrasound
