#pragma once
// Timestamped robot poses, and the pose at any time between two of them: the tracking half of a
// tracked ultrasound frame. Frames and robot samples come from different clocks' ticks (images
// at 20-60 Hz, FK at 1 kHz), so a frame's pose is interpolated between the two samples around
// its timestamp: linear in translation, SLERP in rotation (shortest arc).
//
//   PoseTrack track(0.05);             // samples further apart than 50 ms are not bridged
//   track.add(t, base_T_probe);        // strictly increasing t
//   auto pose = track.at(t_frame);     // std::nullopt outside the samples or across a gap
//
// Not RT: add() may allocate. Bad input (a time that does not increase, a non-finite time or
// pose, a rotation that is not one) is a PoseTrackError naming the field and the value.
#include <Eigen/Geometry>
#include <optional>
#include <stdexcept>
#include <vector>

namespace ius::ultrasound {

struct PoseTrackError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The pose a fraction f in [0, 1] of the way from a to b (f = 0: a, f = 1: b).
Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                  double fraction);

struct TimedPose {
  double timestamp_s = 0.0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
};

class PoseTrack {
 public:
  // max_gap_s: two samples further apart than this do not bracket a valid pose (a lost tracking
  // stretch must give INVALID frames, not a straight line across it).
  explicit PoseTrack(double max_gap_s = 0.05);

  void add(double timestamp_s, const Eigen::Isometry3d& pose);
  // The pose at t, or nullopt when t is outside [first, last] or the bracketing samples are more
  // than max_gap_s apart. A time equal to a sample's gives that sample exactly.
  std::optional<Eigen::Isometry3d> at(double timestamp_s) const;

  // Drops the samples no longer needed for times >= t (keeps the one just before t).
  void discardBefore(double timestamp_s);

  bool empty() const { return samples_.empty(); }
  double lastTimestamp() const { return samples_.back().timestamp_s; }
  const std::vector<TimedPose>& samples() const { return samples_; }

 private:
  double max_gap_s_;
  std::vector<TimedPose> samples_;
};

}  // namespace ius::ultrasound
