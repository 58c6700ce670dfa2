#pragma once
// A short history of the robot's joint positions, polled from ius-control's robot-state channel,
// and the joint position at any time inside it: the pose a camera frame was taken at.
//
// Contract: samples are pushed in increasing time (a sample not later than the newest is
// ignored: the channel gives the same cycle again between two polls); the oldest fall out past
// `capacity`. jointsAt(t) interpolates linearly between the two samples that bracket t, and
// refuses (nullopt) when t is outside the history or the bracketing samples are more than
// max_gap_s apart (a frame whose pose cannot be known to the arm's motion in between). A sample
// exactly at t is used as is. Linear interpolation of the joint angles is exact for motion
// linear in time and, between 1 kHz samples, far below the encoders' resolution otherwise.
// Not thread-safe (one polling thread owns it).
#include <cstddef>
#include <deque>
#include <optional>

#include "control/model/model.hpp"

namespace ius::perception {

struct StateSample {
  double t_s = 0.0;        // in the link's time base (see RobotLink::sampleTime)
  double control_s = 0.0;  // the controller's own clock: its cycle count / rate (moves run on it)
  model::JointVector q = model::JointVector::Zero();
  model::JointVector qdot = model::JointVector::Zero();
};

class StateHistory {
 public:
  // Throws std::invalid_argument naming the field if capacity < 2 or max_gap_s <= 0.
  explicit StateHistory(std::size_t capacity = 4096, double max_gap_s = 0.05);

  // False (ignored) if not later than the newest sample.
  bool push(const StateSample& sample);
  // The joint position at t_s, or nullopt (outside the history, or a gap above max_gap_s).
  std::optional<model::JointVector> jointsAt(double t_s) const;

  std::optional<StateSample> newest() const;
  std::size_t size() const { return samples_.size(); }
  double maxGap() const { return max_gap_s_; }
  void clear() { samples_.clear(); }

 private:
  std::size_t capacity_;
  double max_gap_s_;
  std::deque<StateSample> samples_;
};

}  // namespace ius::perception
