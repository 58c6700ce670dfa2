#include "ipc/openigtlink/igtl_messages.hpp"

#include <igtlImageMessage.h>
#include <igtlPolyDataMessage.h>
#include <igtlTransformMessage.h>

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace ius::igtl {
namespace {

[[noreturn]] void badInput(const std::string& field, const std::string& value,
                           const std::string& why) {
  throw std::invalid_argument("OpenIGTLink " + field + " = " + value + ": " + why);
}

std::string toText(double value) {
  std::ostringstream text;
  text.precision(17);
  text << value;
  return text.str();
}

void checkDeviceName(const std::string& device_name) {
  if (device_name.empty() || device_name.size() > kIgtlMaxDeviceNameChars) {
    badInput("device_name", "'" + device_name + "'",
             "must have 1 to " + std::to_string(kIgtlMaxDeviceNameChars) +
                 " characters (the header's name field)");
  }
}

void checkPose(const std::string& field, const Eigen::Isometry3d& pose) {
  if (!pose.matrix().allFinite()) badInput(field, "(non-finite matrix)", "must be finite");
}

// OpenIGTLink's time stamp is unsigned 32.32 fixed point seconds.
void setTimeStamp(::igtl::MessageBase& message, double timestamp_s) {
  if (!std::isfinite(timestamp_s) || timestamp_s < 0.0 || timestamp_s >= 4294967296.0) {
    badInput("timestamp_s", toText(timestamp_s), "must be finite and in [0, 2^32) s");
  }
  const double whole = std::floor(timestamp_s);
  const double fraction = std::ldexp(timestamp_s - whole, 32);
  const auto frac = static_cast<unsigned int>(std::min(fraction, 4294967295.0));
  message.SetTimeStamp(static_cast<unsigned int>(whole), frac);
}

PackedMessage bytesOf(::igtl::MessageBase& message) {
  message.Pack();
  const auto* data = static_cast<const std::uint8_t*>(message.GetPackPointer());
  return PackedMessage(data, data + message.GetPackSize());
}

// Rotation and translation (mm) of a base-frame pose into OpenIGTLink's row-major float matrix.
void toIgtlMatrix(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation_m,
                  ::igtl::Matrix4x4& matrix) {
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) matrix[row][col] = static_cast<float>(rotation(row, col));
    matrix[row][3] = static_cast<float>(translation_m[row] * kMillimetresPerMetre);
  }
  matrix[3][0] = matrix[3][1] = matrix[3][2] = 0.0f;
  matrix[3][3] = 1.0f;
}

}  // namespace

Eigen::Vector3d imageGridCentre(const Eigen::Isometry3d& base_T_image, int cols, int rows,
                                double pixel_spacing_x_m, double pixel_spacing_y_m) {
  const Eigen::Vector3d centre_in_image(pixel_spacing_x_m * (cols - 1) / 2.0,
                                        pixel_spacing_y_m * (rows - 1) / 2.0, 0.0);
  return base_T_image * centre_in_image;
}

PackedMessage packTransformMessage(const std::string& device_name,
                                   const Eigen::Isometry3d& base_T_probe, double timestamp_s) {
  checkDeviceName(device_name);
  checkPose("base_T_probe", base_T_probe);
  auto message = ::igtl::TransformMessage::New();
  message->SetDeviceName(device_name.c_str());
  setTimeStamp(*message, timestamp_s);
  ::igtl::Matrix4x4 matrix;
  toIgtlMatrix(base_T_probe.rotation(), base_T_probe.translation(), matrix);
  message->SetMatrix(matrix);
  return bytesOf(*message);
}

PackedMessage packImageMessage(const std::string& device_name, const cv::Mat& image_u8,
                               double pixel_spacing_x_m, double pixel_spacing_y_m,
                               const Eigen::Isometry3d& base_T_image, double timestamp_s) {
  checkDeviceName(device_name);
  checkPose("base_T_image", base_T_image);
  if (image_u8.type() != CV_8UC1) {
    badInput("image_u8.type", std::to_string(image_u8.type()), "must be CV_8UC1 (0)");
  }
  if (image_u8.empty()) badInput("image_u8", "(empty)", "must have at least one pixel");
  if (!(pixel_spacing_x_m > 0.0) || !std::isfinite(pixel_spacing_x_m)) {
    badInput("pixel_spacing_x_m", toText(pixel_spacing_x_m), "must be finite and > 0");
  }
  if (!(pixel_spacing_y_m > 0.0) || !std::isfinite(pixel_spacing_y_m)) {
    badInput("pixel_spacing_y_m", toText(pixel_spacing_y_m), "must be finite and > 0");
  }
  const int cols = image_u8.cols;
  const int rows = image_u8.rows;

  auto message = ::igtl::ImageMessage::New();
  message->SetDeviceName(device_name.c_str());
  setTimeStamp(*message, timestamp_s);
  message->SetDimensions(cols, rows, 1);
  // k spacing is arbitrary for one slice (it scales no offset: size_k - 1 = 0).
  message->SetSpacing(static_cast<float>(pixel_spacing_x_m * kMillimetresPerMetre),
                      static_cast<float>(pixel_spacing_y_m * kMillimetresPerMetre), 1.0f);
  message->SetScalarTypeToUint8();
  message->SetNumComponents(1);
  message->SetEndian(::igtl::ImageMessage::ENDIAN_LITTLE);
  message->SetCoordinateSystem(::igtl::ImageMessage::COORDINATE_RAS);
  ::igtl::Matrix4x4 matrix;
  toIgtlMatrix(base_T_image.rotation(),
               imageGridCentre(base_T_image, cols, rows, pixel_spacing_x_m, pixel_spacing_y_m),
               matrix);
  message->SetMatrix(matrix);
  message->AllocateScalars();
  // i (columns) runs fastest, then j (rows): OpenCV's row-major order, row by row since a
  // cv::Mat view need not be continuous.
  auto* pixels = static_cast<std::uint8_t*>(message->GetScalarPointer());
  for (int row = 0; row < rows; ++row) {
    std::memcpy(pixels + static_cast<std::size_t>(row) * cols, image_u8.ptr<std::uint8_t>(row),
                static_cast<std::size_t>(cols));
  }
  return bytesOf(*message);
}

PackedMessage packPolyDataMessage(const std::string& device_name,
                                  const std::vector<Eigen::Vector3d>& vertices_m,
                                  const std::vector<std::array<int, 3>>& triangles,
                                  double timestamp_s) {
  checkDeviceName(device_name);
  auto points = ::igtl::PolyDataPointArray::New();
  points->SetNumberOfPoints(static_cast<int>(vertices_m.size()));
  for (std::size_t i = 0; i < vertices_m.size(); ++i) {
    const Eigen::Vector3d& vertex = vertices_m[i];
    if (!vertex.allFinite()) {
      badInput("vertices_m[" + std::to_string(i) + "]", "(non-finite)", "must be finite");
    }
    const Eigen::Vector3d mm = vertex * kMillimetresPerMetre;
    points->SetPoint(static_cast<unsigned int>(i), static_cast<float>(mm.x()),
                     static_cast<float>(mm.y()), static_cast<float>(mm.z()));
  }
  auto polygons = ::igtl::PolyDataCellArray::New();
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    ::igtlUint32 cell[3];
    for (int corner = 0; corner < 3; ++corner) {
      const int index = triangles[t][corner];
      if (index < 0 || static_cast<std::size_t>(index) >= vertices_m.size()) {
        badInput("triangles[" + std::to_string(t) + "][" + std::to_string(corner) + "]",
                 std::to_string(index),
                 "must index a vertex, in [0, " + std::to_string(vertices_m.size()) + ")");
      }
      cell[corner] = static_cast<::igtlUint32>(index);
    }
    polygons->AddCell(3, cell);
  }
  auto message = ::igtl::PolyDataMessage::New();
  message->SetDeviceName(device_name.c_str());
  setTimeStamp(*message, timestamp_s);
  message->SetPoints(points);
  message->SetPolygons(polygons);
  return bytesOf(*message);
}

}  // namespace ius::igtl
