#pragma once
// A real ultrasound machine's video output as B-mode frames: a frame source (a V4L2 capture
// device through the camera driver's camera::V4l2Capture, or a recorded folder of frames) whose
// frames are cropped to the B-mode region of the machine's screen and turned into UsImage with
// the board's pixel spacing (ultrasound.grabber: crop, spacing_m).
//
// Colour frames become brightness by their luminance (BT.601 weights; the machine draws B-mode
// in grey, so this is its grey level). A frame smaller than the crop is an error naming
// ultrasound.grabber.crop and both sizes. Not for the RT path.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "board/board.hpp"
#include "drivers/camera/v4l2_capture.hpp"
#include "ultrasound/us_frame.hpp"

namespace ius::ultrasound {

// The crop of one frame (CV_8UC3 BGR or CV_8UC1), as a UsImage with the board's spacing.
UsImage cropToUsImage(const cv::Mat& frame, const board::UsGrabber& grabber);

// Where the frames come from.
class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // The next frame, or empty when none arrived within timeout_ms (or the recording ended).
  virtual std::optional<camera::CapturedFrame> read(int timeout_ms) = 0;
};

// The capture device the board names (device, size, pixel format, frame rate), through
// camera::V4l2Capture; throws camera::V4l2Error naming the device when it cannot be opened.
class V4l2FrameSource final : public FrameSource {
 public:
  explicit V4l2FrameSource(const board::UsGrabber& grabber);
  std::optional<camera::CapturedFrame> read(int timeout_ms) override;

 private:
  camera::V4l2Capture capture_;
};

// The capture device's options from the board (what V4l2FrameSource opens with).
camera::V4l2Options v4l2Options(const board::UsGrabber& grabber);

// A recorded machine output: the image files of a folder (PNG, name order), at `fps`
// (timestamps index / fps). Throws std::runtime_error naming the folder when it holds none.
class RecordedFrameSource final : public FrameSource {
 public:
  RecordedFrameSource(const std::filesystem::path& folder, double fps);
  std::optional<camera::CapturedFrame> read(int timeout_ms) override;
  std::size_t size() const { return files_.size(); }

 private:
  std::vector<std::filesystem::path> files_;
  double fps_ = 30.0;
  std::size_t next_ = 0;
};

struct GrabbedFrame {
  UsImage image;
  double timestamp_s = 0.0;  // the source's (driver) timestamp
  std::uint32_t sequence = 0;
};

class UsGrabber {
 public:
  UsGrabber(const board::UsGrabber& grabber, std::unique_ptr<FrameSource> source);
  // The board's grabber on its V4L2 device; throws std::invalid_argument when the board has none.
  static UsGrabber fromBoard(const board::Board& board);
  std::optional<GrabbedFrame> read(int timeout_ms);

 private:
  board::UsGrabber grabber_;
  std::unique_ptr<FrameSource> source_;
};

}  // namespace ius::ultrasound
