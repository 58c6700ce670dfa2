#include "perception/core/aruco_dictionary.hpp"

#include <map>
#include <stdexcept>

namespace ius::perception {

cv::Ptr<cv::aruco::Dictionary> arucoDictionary(const std::string& name) {
  static const std::map<std::string, cv::aruco::PREDEFINED_DICTIONARY_NAME> kNames = {
      {"DICT_4X4_50", cv::aruco::DICT_4X4_50},
      {"DICT_4X4_100", cv::aruco::DICT_4X4_100},
      {"DICT_4X4_250", cv::aruco::DICT_4X4_250},
      {"DICT_4X4_1000", cv::aruco::DICT_4X4_1000},
      {"DICT_5X5_50", cv::aruco::DICT_5X5_50},
      {"DICT_5X5_100", cv::aruco::DICT_5X5_100},
      {"DICT_5X5_250", cv::aruco::DICT_5X5_250},
      {"DICT_6X6_50", cv::aruco::DICT_6X6_50},
      {"DICT_6X6_250", cv::aruco::DICT_6X6_250},
      {"DICT_7X7_50", cv::aruco::DICT_7X7_50},
      {"DICT_ARUCO_ORIGINAL", cv::aruco::DICT_ARUCO_ORIGINAL},
  };
  const auto it = kNames.find(name);
  if (it == kNames.end()) {
    throw std::invalid_argument("markers.dictionary = '" + name +
                                "' is not a known OpenCV aruco dictionary (e.g. DICT_4X4_50)");
  }
  return cv::aruco::getPredefinedDictionary(it->second);
}

}  // namespace ius::perception
