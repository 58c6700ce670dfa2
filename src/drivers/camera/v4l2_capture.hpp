#pragma once
// Streaming capture from one V4L2 node (uvcvideo: a D435 exposes colour and depth as separate
// nodes, no librealsense needed): VIDIOC_QUERYCAP, format choice over VIDIOC_ENUM_FMT, S_FMT,
// S_PARM (frame rate, best effort), REQBUFS with mmap buffers, QBUF/DQBUF streaming; poll() bounds
// every wait. Any failure throws V4l2Error naming the device, the ioctl and errno's text.
// Not for the RT path (perception runs outside it).
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "drivers/camera/rgbd_frame.hpp"
#include "drivers/camera/v4l2_format.hpp"

namespace ius::camera {

struct V4l2Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct V4l2Options {
  std::string device;  // e.g. /dev/video2
  int width = 640;
  int height = 480;
  std::vector<PixelFormat> formats = {PixelFormat::kYuyv, PixelFormat::kMjpg};  // preference
  int fps = 30;
  int buffers = 4;
};

struct CapturedFrame {
  cv::Mat image;             // CV_8UC3 BGR (colour) or CV_16UC1 (depth, device units)
  double timestamp_s = 0.0;  // driver timestamp (CLOCK_MONOTONIC on uvcvideo)
  std::uint32_t sequence = 0;
};

class V4l2Capture {
 public:
  // Opens, negotiates, maps the buffers and starts streaming.
  explicit V4l2Capture(V4l2Options options);
  ~V4l2Capture();
  V4l2Capture(const V4l2Capture&) = delete;
  V4l2Capture& operator=(const V4l2Capture&) = delete;

  // The next frame, or empty if none arrived within timeout_ms. Throws V4l2Error on a device
  // error, std::invalid_argument for a corrupt buffer (which is requeued first).
  std::optional<CapturedFrame> read(int timeout_ms);

  PixelFormat pixelFormat() const { return pixel_format_; }
  const ImageFormat& format() const { return format_; }
  const std::string& driver() const { return driver_; }
  const std::string& card() const { return card_; }
  const std::string& device() const { return options_.device; }

 private:
  // ioctl with EINTR retry; throws V4l2Error "<device>: <name>: <strerror> (errno N)".
  void control(unsigned long request, void* arg, const char* name) const;
  void negotiate();
  void mapBuffers();
  void stop() noexcept;

  V4l2Options options_;
  int fd_ = -1;
  bool streaming_ = false;
  std::string driver_, card_;
  PixelFormat pixel_format_ = PixelFormat::kYuyv;
  ImageFormat format_;
  struct Buffer {
    void* start = nullptr;
    std::size_t length = 0;
  };
  std::vector<Buffer> buffers_;
};

// A D435 over plain V4L2: the colour and depth nodes read in turn into one RgbdFrame. The D435's
// colour is NOT registered to depth in hardware; callers that need registered colour must warp
// it (perception's fusion uses depth only, the localiser needs the pair aligned).
class V4l2RgbdSource {
 public:
  V4l2RgbdSource(V4l2Options color, V4l2Options depth, double depth_unit_m);
  // Empty if either stream times out.
  std::optional<RgbdFrame> read(int timeout_ms);

 private:
  V4l2Capture color_, depth_;
  double depth_unit_m_;
};

}  // namespace ius::camera
