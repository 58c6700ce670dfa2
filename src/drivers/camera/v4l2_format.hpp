#pragma once
// V4L2 format negotiation as pure functions (no device): which pixel format to ask for among what
// the device offers, whether the format the driver actually set (VIDIOC_S_FMT may adjust it) is
// usable, and decoding one buffer, honouring the driver's row stride, into the frame types the
// pipeline uses (BGR colour, CV_16U depth).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace ius::camera {

enum class PixelFormat { kYuyv, kMjpg, kZ16 };

std::uint32_t fourcc(PixelFormat format);
std::optional<PixelFormat> pixelFormatFromFourcc(std::uint32_t code);
std::string fourccName(std::uint32_t code);  // "YUYV"; unprintable bytes as hex
const char* toString(PixelFormat format);
bool isDepth(PixelFormat format);

// Parses "YUYV", "MJPG" or "Z16" (the board's names); throws std::invalid_argument naming it.
PixelFormat parsePixelFormat(const std::string& name);

// The first of `preferred` among `offered` (fourccs from VIDIOC_ENUM_FMT). Empty and `error`
// set (naming what the device offers) when none matches.
std::optional<PixelFormat> chooseFormat(const std::vector<std::uint32_t>& offered,
                                        const std::vector<PixelFormat>& preferred,
                                        std::string* error = nullptr);

struct ImageFormat {
  std::uint32_t fourcc = 0;
  int width = 0;
  int height = 0;
  std::uint32_t bytes_per_line = 0;  // 0 for compressed formats
  std::uint32_t size_image = 0;
};

// Bytes per pixel of the packed formats (YUYV 2, Z16 2); 0 for MJPG.
int bytesPerPixel(PixelFormat format);

// Empty when `got` (what S_FMT returned) serves `wanted`; else the field, value and expectation.
std::string checkNegotiatedFormat(const ImageFormat& wanted, const ImageFormat& got);

// Decodes one dequeued buffer of `bytes_used` bytes. Throws std::invalid_argument naming the
// format and sizes for a short or corrupt buffer.
cv::Mat decodeFrame(const ImageFormat& format, const std::uint8_t* data, std::size_t bytes_used);

}  // namespace ius::camera
