#pragma once
// Perception consumes the camera drivers' frame type (drivers/camera/rgbd_frame.hpp, the layer
// below); this only gives it its perception name.
#include "drivers/camera/rgbd_frame.hpp"

namespace ius::perception {

using RgbdFrame = camera::RgbdFrame;

}  // namespace ius::perception
