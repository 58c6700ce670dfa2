#include "drivers/camera/v4l2_capture.hpp"

#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <unistd.h>

namespace ius::camera {
namespace {

static_assert(V4L2_PIX_FMT_YUYV == 0x56595559u, "fourcc codes must match v4l2_format.cpp");

std::string errnoText(int err) {
  return std::string(std::strerror(err)) + " (errno " + std::to_string(err) + ")";
}

}  // namespace

V4l2Capture::V4l2Capture(V4l2Options options) : options_(std::move(options)) {
  if (options_.buffers < 2) {
    throw V4l2Error(options_.device + ": buffers = " + std::to_string(options_.buffers) +
                    " (need >= 2 to stream)");
  }
  fd_ = ::open(options_.device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) throw V4l2Error(options_.device + ": open: " + errnoText(errno));
  try {
    v4l2_capability cap{};
    control(VIDIOC_QUERYCAP, &cap, "VIDIOC_QUERYCAP");
    driver_ = reinterpret_cast<const char*>(cap.driver);
    card_ = reinterpret_cast<const char*>(cap.card);
    const std::uint32_t caps =
        (cap.capabilities & V4L2_CAP_DEVICE_CAPS) ? cap.device_caps : cap.capabilities;
    if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) {
      throw V4l2Error(options_.device + ": VIDIOC_QUERYCAP: '" + card_ + "' (" + driver_ +
                      ") is not a streaming video capture device");
    }
    negotiate();
    mapBuffers();
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    control(VIDIOC_STREAMON, &type, "VIDIOC_STREAMON");
    streaming_ = true;
  } catch (...) {
    stop();
    throw;
  }
}

V4l2Capture::~V4l2Capture() {
  stop();
}

void V4l2Capture::control(unsigned long request, void* arg, const char* name) const {
  int r;
  do {
    r = ::ioctl(fd_, request, arg);
  } while (r < 0 && errno == EINTR);
  if (r < 0) throw V4l2Error(options_.device + ": " + name + ": " + errnoText(errno));
}

void V4l2Capture::negotiate() {
  std::vector<std::uint32_t> offered;
  for (std::uint32_t i = 0;; ++i) {
    v4l2_fmtdesc desc{};
    desc.index = i;
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (::ioctl(fd_, VIDIOC_ENUM_FMT, &desc) < 0) {
      if (errno == EINVAL) break;  // the end of the list
      throw V4l2Error(options_.device + ": VIDIOC_ENUM_FMT: " + errnoText(errno));
    }
    offered.push_back(desc.pixelformat);
  }
  std::string why;
  const std::optional<PixelFormat> choice = chooseFormat(offered, options_.formats, &why);
  if (!choice) throw V4l2Error(options_.device + ": VIDIOC_ENUM_FMT: " + why);
  pixel_format_ = *choice;

  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(options_.width);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(options_.height);
  fmt.fmt.pix.pixelformat = fourcc(pixel_format_);
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  control(VIDIOC_S_FMT, &fmt, "VIDIOC_S_FMT");
  ImageFormat wanted{fourcc(pixel_format_), options_.width, options_.height, 0, 0};
  format_ = {fmt.fmt.pix.pixelformat, int(fmt.fmt.pix.width), int(fmt.fmt.pix.height),
             fmt.fmt.pix.bytesperline, fmt.fmt.pix.sizeimage};
  const std::string mismatch = checkNegotiatedFormat(wanted, format_);
  if (!mismatch.empty())
    throw V4l2Error(options_.device + ": VIDIOC_S_FMT: driver set " + mismatch);

  // Frame rate: best effort (not every node supports S_PARM; the stream still works).
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  parm.parm.capture.timeperframe.numerator = 1;
  parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(options_.fps);
  (void)::ioctl(fd_, VIDIOC_S_PARM, &parm);
}

void V4l2Capture::mapBuffers() {
  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(options_.buffers);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  control(VIDIOC_REQBUFS, &req, "VIDIOC_REQBUFS");
  if (req.count < 2) {
    throw V4l2Error(options_.device + ": VIDIOC_REQBUFS: driver granted " +
                    std::to_string(req.count) + " buffers (need >= 2)");
  }
  for (std::uint32_t i = 0; i < req.count; ++i) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = i;
    control(VIDIOC_QUERYBUF, &buf, "VIDIOC_QUERYBUF");
    void* start =
        ::mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, buf.m.offset);
    if (start == MAP_FAILED) {
      throw V4l2Error(options_.device + ": mmap of buffer " + std::to_string(i) + ": " +
                      errnoText(errno));
    }
    buffers_.push_back({start, buf.length});
    control(VIDIOC_QBUF, &buf, "VIDIOC_QBUF");
  }
}

std::optional<CapturedFrame> V4l2Capture::read(int timeout_ms) {
  pollfd p{fd_, POLLIN, 0};
  int r;
  do {
    r = ::poll(&p, 1, timeout_ms);
  } while (r < 0 && errno == EINTR);
  if (r < 0) throw V4l2Error(options_.device + ": poll: " + errnoText(errno));
  if (r == 0) return std::nullopt;
  if (p.revents & (POLLERR | POLLHUP | POLLNVAL)) {
    throw V4l2Error(options_.device + ": poll: device error (revents " + std::to_string(p.revents) +
                    "), unplugged?");
  }
  v4l2_buffer buf{};
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  if (::ioctl(fd_, VIDIOC_DQBUF, &buf) < 0) {
    if (errno == EAGAIN) return std::nullopt;  // woken without a filled buffer
    throw V4l2Error(options_.device + ": VIDIOC_DQBUF: " + errnoText(errno));
  }
  CapturedFrame frame;
  frame.timestamp_s = buf.timestamp.tv_sec + buf.timestamp.tv_usec * 1e-6;
  frame.sequence = buf.sequence;
  const bool corrupt = (buf.flags & V4L2_BUF_FLAG_ERROR) != 0 || buf.index >= buffers_.size();
  std::string decode_error;
  if (!corrupt) {
    try {
      frame.image = decodeFrame(
          format_, static_cast<const std::uint8_t*>(buffers_[buf.index].start), buf.bytesused);
    } catch (const std::invalid_argument& e) {
      decode_error = e.what();
    }
  }
  control(VIDIOC_QBUF, &buf, "VIDIOC_QBUF");  // give the buffer back before reporting
  if (corrupt) {
    throw std::invalid_argument(options_.device + ": buffer " + std::to_string(buf.index) +
                                " flagged V4L2_BUF_FLAG_ERROR");
  }
  if (!decode_error.empty()) throw std::invalid_argument(options_.device + ": " + decode_error);
  return frame;
}

void V4l2Capture::stop() noexcept {
  if (fd_ < 0) return;
  if (streaming_) {
    v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)::ioctl(fd_, VIDIOC_STREAMOFF, &type);
    streaming_ = false;
  }
  for (const Buffer& b : buffers_) ::munmap(b.start, b.length);
  buffers_.clear();
  ::close(fd_);
  fd_ = -1;
}

namespace {
V4l2Options withFormats(V4l2Options options, std::vector<PixelFormat> formats) {
  options.formats = std::move(formats);
  return options;
}
}  // namespace

V4l2RgbdSource::V4l2RgbdSource(V4l2Options color, V4l2Options depth, double depth_unit_m)
    : color_(color.formats.empty()
                 ? withFormats(std::move(color), {PixelFormat::kYuyv, PixelFormat::kMjpg})
                 : std::move(color)),
      depth_(withFormats(std::move(depth), {PixelFormat::kZ16})),
      depth_unit_m_(depth_unit_m) {}

std::optional<RgbdFrame> V4l2RgbdSource::read(int timeout_ms) {
  const std::optional<CapturedFrame> depth = depth_.read(timeout_ms);
  if (!depth) return std::nullopt;
  const std::optional<CapturedFrame> color = color_.read(timeout_ms);
  if (!color) return std::nullopt;
  RgbdFrame frame;
  frame.color = color->image;
  frame.depth = depth->image;
  frame.depth_unit_m = depth_unit_m_;
  frame.timestamp_s = depth->timestamp_s;
  return frame;
}

}  // namespace ius::camera
