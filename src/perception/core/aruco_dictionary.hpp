#pragma once
// Maps the board's dictionary name (e.g. "DICT_4X4_50") to OpenCV's predefined dictionary.
#include <string>

#include <opencv2/aruco.hpp>

namespace ius::perception {

// Throws std::invalid_argument naming the unknown dictionary.
cv::Ptr<cv::aruco::Dictionary> arucoDictionary(const std::string& name);

}  // namespace ius::perception
