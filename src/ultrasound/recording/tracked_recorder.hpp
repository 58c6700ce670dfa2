#pragma once
// The tracked recorder: pairs each ultrasound frame with the probe pose at the frame's time and
// the probe's state (F/T reading, surface coordinates rho), ready for compounding or for a
// sequence file (sequence_file.hpp).
//
//   base_T_image(t) = base_T_probe(t) * probe_T_image
//
// base_T_probe(t) is interpolated (pose_track.hpp) between the robot samples bracketing t, so a
// frame may arrive before the robot sample after it: such a frame waits, and is resolved by the
// next addProbePose() at or after its time. finish() marks the frames still waiting INVALID
// (pose_valid = false) and returns the sequence; a frame before the first robot sample, or in a
// tracking gap, is INVALID at once.
//
//   TrackedRecorder recorder(probe_T_image);
//   recorder.addProbePose(t_robot, fk(q));     // every robot cycle (or decimated)
//   recorder.addFrame(image, t_image, wrench, rho);
//   std::vector<RecordedFrame> sweep = recorder.finish();
//
// Not RT (it stores images): run it beside the control loop, fed from its published state.
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "ultrasound/recording/pose_track.hpp"
#include "ultrasound/us_frame.hpp"

namespace ius::ultrasound {

// One recorded frame: the tracked image plus the probe's state at its time.
struct RecordedFrame {
  TrackedUsFrame frame;
  std::array<double, 6> wrench{};  // F/T reading: fx fy fz (N), tx ty tz (N m), sensor frame
  std::array<double, 4> rho{};     // surface coordinates s1 (m), s2 (m), d (m), psi (rad)
};

class TrackedRecorder {
 public:
  // probe_T_image is checked (probe_calibration.hpp); max_pose_gap_s as in PoseTrack.
  explicit TrackedRecorder(const Eigen::Isometry3d& probe_T_image, double max_pose_gap_s = 0.05);

  void addProbePose(double timestamp_s, const Eigen::Isometry3d& base_T_probe);
  // Frames must come in time order; throws PoseTrackError naming timestamp_s otherwise.
  void addFrame(UsImage image, double timestamp_s, const std::array<double, 6>& wrench,
                const std::array<double, 4>& rho);

  // Frames resolved so far (their poses are final), in time order.
  std::size_t resolvedCount() const { return resolved_; }
  const std::vector<RecordedFrame>& frames() const { return frames_; }

  std::vector<RecordedFrame> finish();

 private:
  void resolvePending();

  Eigen::Isometry3d probe_T_image_;
  PoseTrack track_;
  std::vector<RecordedFrame> frames_;
  std::size_t resolved_ = 0;  // frames_[0, resolved_) have their final pose
};

}  // namespace ius::ultrasound
