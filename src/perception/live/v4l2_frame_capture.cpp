#include "perception/live/v4l2_frame_capture.hpp"

#include <stdexcept>

#include "drivers/camera/v4l2_capture.hpp"

namespace ius::perception {

V4l2FrameCapture::V4l2FrameCapture(const board::Board& board, int timeout_ms)
    : timeout_ms_(timeout_ms) {
  if (!board.camera) throw std::invalid_argument("board has no sensors.camera section");
  const board::Camera& c = *board.camera;
  camera::V4l2Options color;
  color.device = c.color_device;
  color.width = c.width;
  color.height = c.height;
  camera::V4l2Options depth = color;
  depth.device = c.depth_device;
  depth.formats = {camera::PixelFormat::kZ16};
  devices_ = c.color_device + " + " + c.depth_device;
  source_ = std::make_unique<camera::V4l2RgbdSource>(color, depth, c.depth_unit_m);
}

V4l2FrameCapture::~V4l2FrameCapture() = default;

std::optional<RgbdFrame> V4l2FrameCapture::capture(std::uint64_t /*seed*/) {
  return source_->read(timeout_ms_);
}

std::string V4l2FrameCapture::describe() const {
  return "v4l2 (" + devices_ + ")";
}

}  // namespace ius::perception
