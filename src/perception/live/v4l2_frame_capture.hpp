#pragma once
// A real board's camera: the D435's colour and depth V4L2 nodes named by the board
// (sensors.camera color_device, depth_device, width, height). Frames carry the driver's
// timestamp (CLOCK_MONOTONIC on uvcvideo), the FreeRunningLink's time base. The colour is not
// registered to depth in hardware (see camera::V4l2RgbdSource): fusion uses depth only.
#include <memory>

#include "board/board.hpp"
#include "perception/live/frame_capture.hpp"

namespace ius::camera {
class V4l2RgbdSource;
}

namespace ius::perception {

class V4l2FrameCapture final : public FrameCapture {
 public:
  // Opens both nodes; throws camera::V4l2Error naming the device, std::invalid_argument if the
  // board has no camera section.
  explicit V4l2FrameCapture(const board::Board& board, int timeout_ms = 1000);
  ~V4l2FrameCapture() override;
  std::optional<RgbdFrame> capture(std::uint64_t seed) override;
  std::string describe() const override;

 private:
  std::unique_ptr<camera::V4l2RgbdSource> source_;
  std::string devices_;
  int timeout_ms_;
};

}  // namespace ius::perception
