#include "sim/procedure/plant_robot_io.hpp"

#include <cmath>

namespace ius::procedure {

PlantRobotIo::PlantRobotIo(const board::Board& board) : ft_expected_(board.ft.has_value()) {
  if (board.ft) {
    force_range_n_ = board.ft->force_range_n;
    torque_range_nm_ = board.ft->torque_range_nm;
  }
}

void PlantRobotIo::latch(const sim::LoopSample& sample) noexcept {
  sample_ = sample;
  untared_ = sample.wrench;
  saturated_ = false;
  for (int k = 0; k < 6; ++k) {
    const double range = k < 3 ? force_range_n_ : torque_range_nm_;
    if (range > 0.0 && std::fabs(untared_[k]) > range) saturated_ = true;
  }
}

bool PlantRobotIo::read(ipc::RobotStateSample& state) noexcept {
  for (int i = 0; i < 7; ++i) {
    state.q[i] = sample_.q[i];
    state.qdot[i] = sample_.qdot[i];
  }
  if (ft_expected_) {
    for (int k = 0; k < 6; ++k) state.wrench[k] = untared_[k] - tare_[k];
  }
  return true;
}

void PlantRobotIo::sendTorque(const std::array<double, 7>& tau) noexcept {
  for (int i = 0; i < 7; ++i) torque_[i] = drives_enabled_ ? tau[i] : 0.0;
}

}  // namespace ius::procedure
