#include "ultrasound/recording/tracked_recorder.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "ultrasound/recording/probe_calibration.hpp"

namespace ius::ultrasound {

TrackedRecorder::TrackedRecorder(const Eigen::Isometry3d& probe_T_image, double max_pose_gap_s)
    : probe_T_image_(probe_T_image), track_(max_pose_gap_s) {
  checkProbeTImage(probe_T_image, "probe_T_image");
}

void TrackedRecorder::addProbePose(double timestamp_s, const Eigen::Isometry3d& base_T_probe) {
  track_.add(timestamp_s, base_T_probe);
  resolvePending();
  // Frames still to come are after the last one recorded, and the waiting ones after the first
  // unresolved one: samples older than that are no longer needed.
  if (frames_.empty()) return;
  const double keep_from = resolved_ < frames_.size() ? frames_[resolved_].frame.timestamp_s
                                                      : frames_.back().frame.timestamp_s;
  track_.discardBefore(keep_from);
}

void TrackedRecorder::addFrame(UsImage image, double timestamp_s,
                               const std::array<double, 6>& wrench,
                               const std::array<double, 4>& rho) {
  if (!std::isfinite(timestamp_s) ||
      (!frames_.empty() && !(timestamp_s > frames_.back().frame.timestamp_s))) {
    throw PoseTrackError("tracked recorder: frame timestamp_s " + std::to_string(timestamp_s) +
                         " is not finite or does not increase");
  }
  RecordedFrame recorded;
  recorded.frame.image = std::move(image);
  recorded.frame.timestamp_s = timestamp_s;
  recorded.frame.pose_valid = false;
  recorded.wrench = wrench;
  recorded.rho = rho;
  frames_.push_back(std::move(recorded));
  resolvePending();
}

void TrackedRecorder::resolvePending() {
  while (resolved_ < frames_.size()) {
    TrackedUsFrame& frame = frames_[resolved_].frame;
    // Still waiting for the robot sample after it.
    if (track_.empty() || frame.timestamp_s > track_.lastTimestamp()) return;
    const std::optional<Eigen::Isometry3d> base_T_probe = track_.at(frame.timestamp_s);
    frame.pose_valid = base_T_probe.has_value();
    frame.base_T_image =
        frame.pose_valid ? *base_T_probe * probe_T_image_ : Eigen::Isometry3d::Identity();
    ++resolved_;
  }
}

std::vector<RecordedFrame> TrackedRecorder::finish() {
  for (; resolved_ < frames_.size(); ++resolved_) {
    frames_[resolved_].frame.pose_valid = false;
    frames_[resolved_].frame.base_T_image = Eigen::Isometry3d::Identity();
  }
  resolved_ = 0;
  return std::exchange(frames_, {});
}

}  // namespace ius::ultrasound
