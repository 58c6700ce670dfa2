#include "ultrasound/recording/pose_track.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace ius::ultrasound {
namespace {

std::string describe(double value) {
  std::ostringstream out;
  out.precision(17);
  out << value;
  return out.str();
}

void checkPose(const Eigen::Isometry3d& pose, double timestamp_s) {
  const Eigen::Matrix3d r = pose.linear();
  const double orthogonality = (r.transpose() * r - Eigen::Matrix3d::Identity()).norm();
  if (!pose.matrix().allFinite() || orthogonality > 1e-6 || r.determinant() < 0.0) {
    throw PoseTrackError("pose track: pose at timestamp_s " + describe(timestamp_s) +
                         " is not a rigid transform (|R^T R - I| = " + describe(orthogonality) +
                         ")");
  }
}

}  // namespace

Eigen::Isometry3d interpolatePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b,
                                  double fraction) {
  const Eigen::Quaterniond qa(a.linear());
  const Eigen::Quaterniond qb(b.linear());
  // Eigen's slerp takes the shorter arc (it flips qb when qa . qb < 0).
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = qa.slerp(fraction, qb).normalized().toRotationMatrix();
  out.translation() = (1.0 - fraction) * a.translation() + fraction * b.translation();
  return out;
}

PoseTrack::PoseTrack(double max_gap_s) : max_gap_s_(max_gap_s) {
  if (!(max_gap_s > 0.0) || !std::isfinite(max_gap_s)) {
    throw PoseTrackError("pose track: max_gap_s must be positive and finite, got " +
                         describe(max_gap_s));
  }
}

void PoseTrack::add(double timestamp_s, const Eigen::Isometry3d& pose) {
  if (!std::isfinite(timestamp_s)) {
    throw PoseTrackError("pose track: timestamp_s is not finite: " + describe(timestamp_s));
  }
  if (!samples_.empty() && !(timestamp_s > samples_.back().timestamp_s)) {
    throw PoseTrackError("pose track: timestamp_s " + describe(timestamp_s) +
                         " does not increase (last " + describe(samples_.back().timestamp_s) + ")");
  }
  checkPose(pose, timestamp_s);
  samples_.push_back({timestamp_s, pose});
}

std::optional<Eigen::Isometry3d> PoseTrack::at(double timestamp_s) const {
  if (samples_.empty() || !(timestamp_s >= samples_.front().timestamp_s) ||
      !(timestamp_s <= samples_.back().timestamp_s)) {
    return std::nullopt;
  }
  // First sample strictly after t; the one before it is at or before t.
  const auto after =
      std::upper_bound(samples_.begin(), samples_.end(), timestamp_s,
                       [](double t, const TimedPose& sample) { return t < sample.timestamp_s; });
  const TimedPose& before = *(after - 1);
  if (before.timestamp_s == timestamp_s) return before.pose;
  const double gap = after->timestamp_s - before.timestamp_s;
  if (gap > max_gap_s_) return std::nullopt;
  return interpolatePose(before.pose, after->pose, (timestamp_s - before.timestamp_s) / gap);
}

void PoseTrack::discardBefore(double timestamp_s) {
  const auto after =
      std::upper_bound(samples_.begin(), samples_.end(), timestamp_s,
                       [](double t, const TimedPose& sample) { return t < sample.timestamp_s; });
  if (after - samples_.begin() > 1) samples_.erase(samples_.begin(), after - 1);
}

}  // namespace ius::ultrasound
