#include "orchestrator/run/us_acquisition.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "ultrasound/bmode/coupled_crop.hpp"
#include "ultrasound/bmode/simulated_sweep.hpp"
#include "ultrasound/compounding/volume_compounder.hpp"
#include "ultrasound/compounding/volume_file.hpp"
#include "ultrasound/contact/contact_measure.hpp"
#include "ultrasound/recording/sequence_file.hpp"

namespace ius::orchestrator {

namespace {

// A frame keeps at most this many uncoupled lines out of the sequence (as the simulated sweep).
constexpr int kMinCoupledLines = 32;

const board::Ultrasound& simulatedUltrasound(const board::Board& board) {
  if (!board.ultrasound || !board.ultrasound->simulation || board.ultrasound->phantom_file.empty())
    throw std::invalid_argument("board '" + board.name +
                                "': ultrasound.simulation and ultrasound.phantom are needed to "
                                "image the simulated phantom");
  return *board.ultrasound;
}

}  // namespace

UsAcquisition::UsAcquisition(const board::Board& board, std::filesystem::path run_dir)
    : board_(board),
      run_dir_(std::move(run_dir)),
      phantom_(ultrasound::Phantom::fromBoard(board)),
      simulator_(simulatedUltrasound(board), phantom_),
      probe_T_image_(ultrasound::probeTImage(board.ultrasound->probe)) {
  std::filesystem::create_directories(run_dir_ / "us" / "thumbs");
}

double UsAcquisition::acquire(const Eigen::Isometry3d& base_T_probe, double t_s,
                              const std::string& stage, double force_n,
                              const std::array<double, 6>& wrench, const std::array<double, 4>& rho,
                              bool save_thumbnail, bool record) {
  const Eigen::Isometry3d phantom_T_probe = phantom_.baseTPhantom().inverse() * base_T_probe;
  simulator_.couplingFromPhantom(phantom_T_probe, coupling_);
  const int index = next_index_++;
  simulator_.render(phantom_T_probe, coupling_, image_, static_cast<std::uint64_t>(index));
  // The contact measure decides image-guided contact only: in the scan it is not computed.
  const double quality =
      stage == "contact"
          ? ultrasound::centralEchoFraction(image_, board_.ultrasound->confidence.central_fraction)
          : NAN;
  const Eigen::Isometry3d base_T_image = base_T_probe * probe_T_image_;
  if (sink_) sink_(image_, base_T_image, base_T_probe, t_s);

  UsFrameRow row;
  row.index = index;
  row.t_s = t_s;
  row.stage = stage;
  row.force_n = force_n;
  row.contact_quality = quality;
  if (save_thumbnail) {
    char name[64];
    std::snprintf(name, sizeof(name), "us/thumbs/frame_%05d.png", index);
    const cv::Mat view(image_.height, image_.width, CV_8UC1, image_.pixels.data());
    if (cv::imwrite((run_dir_ / name).string(), view)) row.thumbnail = name;
  }
  if (record) {
    const ultrasound::LineRun run = ultrasound::widestCoupledRun(coupling_);
    if (run.count >= kMinCoupledLines) {
      // The pose is exact here: the frame is taken at the cycle whose state the pose is (the
      // clock is held while it is imaged), so no interpolation between robot samples is needed.
      // The sequence keeps the whole frame (one size, as a scanner records it); the volume gets
      // the coupled lines only.
      ultrasound::RecordedFrame recorded;
      recorded.frame.image = image_;
      recorded.frame.base_T_image = base_T_image;
      recorded.frame.timestamp_s = t_s;
      recorded.wrench = wrench;
      recorded.rho = rho;
      sequence_.push_back(std::move(recorded));
      ultrasound::TrackedUsFrame cropped;
      cropped.base_T_image = base_T_image;
      cropped.timestamp_s = t_s;
      ultrasound::cropToLines(image_, simulator_, run, cropped);
      compounded_.push_back(std::move(cropped));
    } else {
      row.pose_valid = false;  // not imaging tissue: kept out of the sequence
    }
  }
  rows_.push_back(std::move(row));
  return quality;
}

void UsAcquisition::writeFrames() const {
  const std::filesystem::path path = run_dir_ / "us" / "frames.csv";
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) throw std::runtime_error("cannot write " + path.string());
  std::fprintf(file, "index,t_s,stage,force_n,contact_quality,pose_valid,thumbnail\n");
  for (const UsFrameRow& r : rows_) {
    std::fprintf(file, "%d,%.6f,%s,%.6g,%.6g,%d,%s\n", r.index, r.t_s, r.stage.c_str(), r.force_n,
                 r.contact_quality, r.pose_valid ? 1 : 0, r.thumbnail.c_str());
  }
  std::fclose(file);
}

CompoundingOutcome UsAcquisition::finish() {
  CompoundingOutcome outcome;
  const std::vector<ultrasound::RecordedFrame>& sequence = sequence_;
  if (sequence.empty()) throw std::runtime_error("no ultrasound frame was recorded in the scan");
  ultrasound::writeSequenceMha(run_dir_ / "us" / "sequence.mha", sequence);
  // The inclusions' region of the dome (as us_inclusion_accuracy): the body above the table
  // where the olives, grapes and blueberries lie.
  const Eigen::Vector3d lo = phantom_.baseTPhantom() * Eigen::Vector3d(-0.040, -0.040, 0.024);
  const Eigen::Vector3d hi = phantom_.baseTPhantom() * Eigen::Vector3d(0.040, 0.040, 0.058);
  ultrasound::VolumeCompounder compounder(
      ultrasound::gridFromBox(Eigen::AlignedBox3d(lo.cwiseMin(hi), lo.cwiseMax(hi)), 0.3e-3), {});
  for (const ultrasound::TrackedUsFrame& frame : compounded_) {
    if (compounder.insert(frame) > 0) ++outcome.frames;
  }
  const ultrasound::CompoundedVolume volume = compounder.finish();
  ultrasound::writeVolumeNrrd(run_dir_ / "us" / "volume.nrrd", volume);
  const Eigen::Isometry3d phantom_T_base = phantom_.baseTPhantom().inverse();
  outcome.inclusions = ultrasound::evaluateInclusions(
      volume, [&](const Eigen::Vector3d& p) { return phantom_.inclusionAt(phantom_T_base * p); });
  outcome.centroid_error_max_m = outcome.inclusions.centroidErrorMax(kScoredDiameter);
  outcome.dice_min = outcome.inclusions.diceMin(kScoredDiameter);
  return outcome;
}

}  // namespace ius::orchestrator
