#include "drivers/camera/frame_codecs.hpp"

#include <algorithm>
#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>

namespace ius::camera {
namespace {
void requireBytes(std::size_t bytes, std::size_t expected, const char* format) {
  if (bytes != expected) {
    throw std::invalid_argument(std::string(format) + " frame has " + std::to_string(bytes) +
                                " bytes, expected " + std::to_string(expected));
  }
}
std::uint8_t clamp8(int v) {
  return static_cast<std::uint8_t>(std::clamp(v, 0, 255));
}
}  // namespace

cv::Mat yuyvToBgr(const std::uint8_t* data, std::size_t bytes, int width, int height) {
  if (width <= 0 || height <= 0 || width % 2)
    throw std::invalid_argument("YUYV width must be even and positive");
  requireBytes(bytes, std::size_t(width) * height * 2, "YUYV");
  cv::Mat out(height, width, CV_8UC3);
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* in = data + std::size_t(v) * width * 2;
    cv::Vec3b* row = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < width; u += 2, in += 4) {
      // BT.601 limited range, integer arithmetic.
      const int d = in[1] - 128, e = in[3] - 128;
      for (int k = 0; k < 2; ++k) {
        const int c = 298 * (in[2 * k] - 16);
        row[u + k] =
            cv::Vec3b(clamp8((c + 516 * d + 128) >> 8), clamp8((c - 100 * d - 208 * e + 128) >> 8),
                      clamp8((c + 409 * e + 128) >> 8));
      }
    }
  }
  return out;
}

cv::Mat mjpegToBgr(const std::uint8_t* data, std::size_t bytes) {
  const cv::Mat buffer(1, static_cast<int>(bytes), CV_8U, const_cast<std::uint8_t*>(data));
  cv::Mat out = cv::imdecode(buffer, cv::IMREAD_COLOR);
  if (out.empty()) throw std::invalid_argument("MJPG frame could not be decoded");
  return out;
}

cv::Mat z16ToDepth(const std::uint8_t* data, std::size_t bytes, int width, int height) {
  requireBytes(bytes, std::size_t(width) * height * 2, "Z16");
  cv::Mat out(height, width, CV_16U);
  for (int v = 0; v < height; ++v) {
    const std::uint8_t* in = data + std::size_t(v) * width * 2;
    std::uint16_t* row = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < width; ++u) row[u] = std::uint16_t(in[2 * u] | (in[2 * u + 1] << 8));
  }
  return out;
}

}  // namespace ius::camera
