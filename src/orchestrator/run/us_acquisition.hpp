#pragma once
// The ultrasound side of a run on the simulated board: the B-mode simulator images the board's
// phantom from the probe pose ius-control publishes (the robot-state channel's probe_tcp, the
// FK of the measured joints), once per frame period of simulated time. Each frame is measured
// for image-guided contact (the central echo fraction), listed in us/frames.csv, optionally
// saved as a thumbnail, and, in the scan stage, recorded with its pose, wrench and rho for the
// tracked sequence (us/sequence.mha, whole frames) and the compounded volume (us/volume.nrrd,
// each frame cropped to its coupled lines as a PLUS clip rectangle would). Frames are deterministic
// for (seed, pose, frame index).
#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "board/board.hpp"
#include "ultrasound/bmode/bmode_simulator.hpp"
#include "ultrasound/compounding/inclusion_metrics.hpp"
#include "ultrasound/phantom/phantom.hpp"
#include "ultrasound/recording/tracked_recorder.hpp"

namespace ius::orchestrator {

struct UsFrameRow {
  int index = 0;
  double t_s = 0.0;
  std::string stage;  // contact | scan
  double force_n = 0.0;
  double contact_quality = 0.0;  // central echo fraction
  bool pose_valid = true;
  std::string thumbnail;  // relative to the run folder; empty: none saved
};

struct CompoundingOutcome {
  std::size_t frames = 0;
  ultrasound::InclusionReport inclusions;
  double centroid_error_max_m = 0.0;  // over inclusions above kScoredDiameter
  double dice_min = 0.0;
};

class UsAcquisition {
 public:
  // Inclusions at least this large are scored (as us_inclusion_accuracy does).
  static constexpr double kScoredDiameter = 8e-3;

  // Throws std::invalid_argument when the board has no simulated ultrasound and phantom.
  UsAcquisition(const board::Board& board, std::filesystem::path run_dir);

  // Called with every frame (full image, its pose in the base frame, its time): live streaming.
  using FrameSink = std::function<void(const ultrasound::UsImage&, const Eigen::Isometry3d&,
                                       const Eigen::Isometry3d& base_T_probe, double t_s)>;
  void setFrameSink(FrameSink sink) { sink_ = std::move(sink); }

  // One frame with the probe at base_T_probe at t_s; returns its contact quality (the central
  // echo fraction) in the contact stage, NaN in the others.
  double acquire(const Eigen::Isometry3d& base_T_probe, double t_s, const std::string& stage,
                 double force_n, const std::array<double, 6>& wrench,
                 const std::array<double, 4>& rho, bool save_thumbnail, bool record);

  const ultrasound::UsImage& lastImage() const { return image_; }
  const std::vector<UsFrameRow>& rows() const { return rows_; }
  const ultrasound::Phantom& phantom() const { return phantom_; }
  std::size_t recordedFrames() const { return sequence_.size(); }

  // us/frames.csv, us/sequence.mha; compounds the recorded frames over the inclusions' region
  // into us/volume.nrrd and scores them against the phantom. Throws when nothing was recorded.
  void writeFrames() const;
  CompoundingOutcome finish();

 private:
  board::Board board_;
  std::filesystem::path run_dir_;
  ultrasound::Phantom phantom_;
  ultrasound::BmodeSimulator simulator_;
  Eigen::Isometry3d probe_T_image_;
  std::vector<ultrasound::RecordedFrame> sequence_;     // whole frames, for us/sequence.mha
  std::vector<ultrasound::TrackedUsFrame> compounded_;  // their coupled lines, for the volume
  ultrasound::UsImage image_;
  std::vector<double> coupling_;
  std::vector<UsFrameRow> rows_;
  FrameSink sink_;
  int next_index_ = 0;
};

}  // namespace ius::orchestrator
