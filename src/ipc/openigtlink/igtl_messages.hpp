#pragma once
// Packing of the three OpenIGTLink (protocol v1 header) messages the live view needs, each into
// the exact byte stream that goes on the wire (58-byte header, body, CRC-64 filled in). Packed
// once, the same bytes are shared by every client's queue.
//
// Units and frames: inputs are in the robot base frame in metres; OpenIGTLink carries floats in
// millimetres, since 3D Slicer's scene is in mm. The base frame is sent as Slicer's RAS frame
// (no axis flip): Slicer then shows the scene as the robot sees it.
//
// IMAGE placement: OpenIGTLink's image matrix gives the pixel axes (unit columns, spacing
// separately) and, as translation, the CENTRE of the pixel grid, not pixel (0, 0). Slicer's
// OpenIGTLinkIF (OpenIGTLinkIO's IGTLTransformToVTKTransform) recovers the corner as
//   origin = centre - R * (spacing * (size - 1) / 2),
// so the translation sent is base_T_image * (sx (cols - 1) / 2, sy (rows - 1) / 2, 0). Pixel
// (u, v) has its centre at image coordinates (u sx, v sy, 0) (see ultrasound/us_frame.hpp).
//
// Bad input throws std::invalid_argument naming the field and the value.
#include <Eigen/Geometry>
#include <array>
#include <cstddef>
#include <cstdint>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace ius::igtl {

using PackedMessage = std::vector<std::uint8_t>;

inline constexpr std::size_t kIgtlHeaderBytes = 58;
inline constexpr std::size_t kIgtlMaxDeviceNameChars = 20;
inline constexpr double kMillimetresPerMetre = 1000.0;

PackedMessage packTransformMessage(const std::string& device_name,
                                   const Eigen::Isometry3d& base_T_probe, double timestamp_s);

PackedMessage packImageMessage(const std::string& device_name, const cv::Mat& image_u8,
                               double pixel_spacing_x_m, double pixel_spacing_y_m,
                               const Eigen::Isometry3d& base_T_image, double timestamp_s);

PackedMessage packPolyDataMessage(const std::string& device_name,
                                  const std::vector<Eigen::Vector3d>& vertices_m,
                                  const std::vector<std::array<int, 3>>& triangles,
                                  double timestamp_s);

// The translation OpenIGTLink's IMAGE matrix carries: the pixel grid's centre, base frame, m.
Eigen::Vector3d imageGridCentre(const Eigen::Isometry3d& base_T_image, int cols, int rows,
                                double pixel_spacing_x_m, double pixel_spacing_y_m);

}  // namespace ius::igtl
