#include "perception/core/camera_intrinsics.hpp"

#include <stdexcept>
#include <string>

namespace ius::perception {

CameraIntrinsics intrinsicsFromBoard(const board::Camera& camera) {
  auto require = [](bool ok, const char* field, double value) {
    if (!ok) {
      throw std::invalid_argument(std::string("sensors.camera.") + field + " = " +
                                  std::to_string(value) + " is out of range");
    }
  };
  require(camera.width > 0 && camera.width <= 8192, "width", camera.width);
  require(camera.height > 0 && camera.height <= 8192, "height", camera.height);
  require(camera.fx > 0.0, "fx", camera.fx);
  require(camera.fy > 0.0, "fy", camera.fy);
  require(camera.cx > 0.0 && camera.cx < camera.width, "cx", camera.cx);
  require(camera.cy > 0.0 && camera.cy < camera.height, "cy", camera.cy);
  CameraIntrinsics k;
  k.width = camera.width;
  k.height = camera.height;
  k.fx = camera.fx;
  k.fy = camera.fy;
  k.cx = camera.cx;
  k.cy = camera.cy;
  return k;
}

}  // namespace ius::perception
