#pragma once
// Decoders for the pixel formats a D435 delivers over plain V4L2 (uvcvideo, no librealsense):
// YUYV 4:2:2 and MJPG colour, Z16 depth (little-endian uint16 in depth units).
#include <cstddef>
#include <cstdint>

#include <opencv2/core.hpp>

namespace ius::camera {

// Throws std::invalid_argument if the buffer size does not match width x height.
cv::Mat yuyvToBgr(const std::uint8_t* data, std::size_t bytes, int width, int height);
cv::Mat mjpegToBgr(const std::uint8_t* data, std::size_t bytes);
cv::Mat z16ToDepth(const std::uint8_t* data, std::size_t bytes, int width, int height);

}  // namespace ius::camera
