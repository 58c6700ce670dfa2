#include "drivers/camera/v4l2_format.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "drivers/camera/frame_codecs.hpp"

namespace ius::camera {
namespace {

constexpr std::uint32_t makeFourcc(char a, char b, char c, char d) {
  return std::uint32_t(std::uint8_t(a)) | (std::uint32_t(std::uint8_t(b)) << 8) |
         (std::uint32_t(std::uint8_t(c)) << 16) | (std::uint32_t(std::uint8_t(d)) << 24);
}
// The same codes as V4L2_PIX_FMT_YUYV, _MJPEG and _Z16 in <linux/videodev2.h>.
constexpr std::uint32_t kYuyv = makeFourcc('Y', 'U', 'Y', 'V');
constexpr std::uint32_t kMjpg = makeFourcc('M', 'J', 'P', 'G');
constexpr std::uint32_t kZ16 = makeFourcc('Z', '1', '6', ' ');

}  // namespace

std::uint32_t fourcc(PixelFormat format) {
  switch (format) {
    case PixelFormat::kYuyv:
      return kYuyv;
    case PixelFormat::kMjpg:
      return kMjpg;
    case PixelFormat::kZ16:
      return kZ16;
  }
  return 0;
}

std::optional<PixelFormat> pixelFormatFromFourcc(std::uint32_t code) {
  if (code == kYuyv) return PixelFormat::kYuyv;
  if (code == kMjpg) return PixelFormat::kMjpg;
  if (code == kZ16) return PixelFormat::kZ16;
  return std::nullopt;
}

std::string fourccName(std::uint32_t code) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = static_cast<char>((code >> (8 * i)) & 0xff);
    if (c >= 0x20 && c < 0x7f) {
      s += c;
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", unsigned(std::uint8_t(c)));
      s += hex;
    }
  }
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

const char* toString(PixelFormat format) {
  switch (format) {
    case PixelFormat::kYuyv:
      return "YUYV";
    case PixelFormat::kMjpg:
      return "MJPG";
    case PixelFormat::kZ16:
      return "Z16";
  }
  return "?";
}

bool isDepth(PixelFormat format) {
  return format == PixelFormat::kZ16;
}

PixelFormat parsePixelFormat(const std::string& name) {
  for (PixelFormat f : {PixelFormat::kYuyv, PixelFormat::kMjpg, PixelFormat::kZ16})
    if (name == toString(f)) return f;
  throw std::invalid_argument("pixel format '" + name + "' is not one of YUYV, MJPG, Z16");
}

std::optional<PixelFormat> chooseFormat(const std::vector<std::uint32_t>& offered,
                                        const std::vector<PixelFormat>& preferred,
                                        std::string* error) {
  for (PixelFormat want : preferred) {
    for (std::uint32_t code : offered)
      if (code == fourcc(want)) return want;
  }
  if (error) {
    std::string wanted, have;
    for (PixelFormat f : preferred) wanted += std::string(wanted.empty() ? "" : ", ") + toString(f);
    for (std::uint32_t c : offered) have += (have.empty() ? "" : ", ") + fourccName(c);
    *error = "pixel format: wanted one of [" + wanted + "], device offers [" +
             (have.empty() ? std::string("nothing") : have) + "]";
  }
  return std::nullopt;
}

int bytesPerPixel(PixelFormat format) {
  return format == PixelFormat::kMjpg ? 0 : 2;
}

std::string checkNegotiatedFormat(const ImageFormat& wanted, const ImageFormat& got) {
  const auto field = [](const std::string& name, const std::string& value,
                        const std::string& expected) {
    return name + " = " + value + ", expected " + expected;
  };
  if (got.fourcc != wanted.fourcc) {
    return field("pixelformat", fourccName(got.fourcc), fourccName(wanted.fourcc));
  }
  if (got.width != wanted.width || got.height != wanted.height) {
    return field("size", std::to_string(got.width) + "x" + std::to_string(got.height),
                 std::to_string(wanted.width) + "x" + std::to_string(wanted.height));
  }
  const std::optional<PixelFormat> format = pixelFormatFromFourcc(got.fourcc);
  if (!format) return field("pixelformat", fourccName(got.fourcc), "YUYV, MJPG or Z16");
  const int bpp = bytesPerPixel(*format);
  if (bpp > 0) {
    const std::uint32_t row = std::uint32_t(got.width) * bpp;
    if (got.bytes_per_line < row) {
      return field("bytesperline", std::to_string(got.bytes_per_line), ">= " + std::to_string(row));
    }
    if (got.size_image < got.bytes_per_line * std::uint32_t(got.height)) {
      return field("sizeimage", std::to_string(got.size_image),
                   ">= " + std::to_string(got.bytes_per_line * std::uint32_t(got.height)));
    }
  }
  return {};
}

cv::Mat decodeFrame(const ImageFormat& format, const std::uint8_t* data, std::size_t bytes_used) {
  const std::optional<PixelFormat> pixel = pixelFormatFromFourcc(format.fourcc);
  if (!pixel) {
    throw std::invalid_argument("pixelformat " + fourccName(format.fourcc) + " is not decodable");
  }
  if (*pixel == PixelFormat::kMjpg) {
    cv::Mat bgr = mjpegToBgr(data, bytes_used);
    if (bgr.cols != format.width || bgr.rows != format.height) {
      throw std::invalid_argument(
          "MJPG frame decodes to " + std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) +
          ", format says " + std::to_string(format.width) + "x" + std::to_string(format.height));
    }
    return bgr;
  }
  if (format.width <= 0 || format.height <= 0) {
    throw std::invalid_argument(std::string(toString(*pixel)) + " format size " +
                                std::to_string(format.width) + "x" + std::to_string(format.height) +
                                " is not positive");
  }
  const std::size_t row = std::size_t(format.width) * bytesPerPixel(*pixel);
  const std::size_t stride = std::max<std::size_t>(format.bytes_per_line, row);
  const std::size_t needed = stride * (format.height - 1) + row;
  if (bytes_used < needed) {
    throw std::invalid_argument(
        std::string(toString(*pixel)) + " buffer has " + std::to_string(bytes_used) + " bytes, " +
        std::to_string(format.width) + "x" + std::to_string(format.height) + " with stride " +
        std::to_string(stride) + " needs " + std::to_string(needed));
  }
  // The codecs take packed rows; drivers may pad each row to bytes_per_line.
  std::vector<std::uint8_t> packed;
  const std::uint8_t* source = data;
  if (stride != row) {
    packed.resize(row * format.height);
    for (int v = 0; v < format.height; ++v)
      std::memcpy(packed.data() + row * v, data + stride * v, row);
    source = packed.data();
  }
  const std::size_t bytes = row * format.height;
  return *pixel == PixelFormat::kYuyv ? yuyvToBgr(source, bytes, format.width, format.height)
                                      : z16ToDepth(source, bytes, format.width, format.height);
}

}  // namespace ius::camera
