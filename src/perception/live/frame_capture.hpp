#pragma once
// Where live frames come from, behind one interface so that the moves, the poses and the fusion
// never know whether a simulator rendered the frame or a camera captured it.
//
// capture() returns one colour + depth frame with timestamp_s in the RobotLink's time base (the
// time the frame shows the scene at); base_T_camera is left for the caller, who takes it from
// the robot-state history at that time. nullopt: no frame (a camera timeout).
#include <cstdint>
#include <optional>
#include <string>

#include "perception/core/rgbd_frame.hpp"

namespace ius::perception {

class FrameCapture {
 public:
  virtual ~FrameCapture() = default;
  // `seed` makes a simulated frame's noise reproducible; a real camera ignores it.
  virtual std::optional<RgbdFrame> capture(std::uint64_t seed) = 0;
  virtual std::string describe() const = 0;
};

}  // namespace ius::perception
