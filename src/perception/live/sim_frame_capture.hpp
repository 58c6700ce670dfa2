#pragma once
// The sim board's camera: renders the work cell at the TRUE camera pose of the frame's time,
// i.e. FK of the robot-state q interpolated at that time, times the board's camera mount, times
// mount_error (a hand-eye error the pipeline does not know), as runSimScan does. The frame's
// time is the newest robot-state sample's time minus exposure_delay_s (mid-exposure lags the
// newest cycle), so its pose is interpolated between two samples like a real camera's.
#include "board/board.hpp"
#include "control/model/model.hpp"
#include "perception/live/frame_capture.hpp"
#include "perception/live/state_history.hpp"
#include "perception/scene/rgbd_renderer.hpp"
#include "perception/scene/sim_scene.hpp"

namespace ius::perception {

class SimFrameCapture final : public FrameCapture {
 public:
  // `scene`, `robot` and `history` must outlive this. Throws std::invalid_argument if the
  // board has no camera section or the model no camera frame.
  SimFrameCapture(const SimScene& scene, const board::Board& board, const model::Model& robot,
                  const StateHistory& history,
                  Eigen::Isometry3d mount_error = Eigen::Isometry3d::Identity(),
                  double exposure_delay_s = 0.004, int render_threads = 2);
  // nullopt when the history has no pose at the frame's time.
  std::optional<RgbdFrame> capture(std::uint64_t seed) override;
  std::string describe() const override { return "sim (rendered at the robot-state pose)"; }

 private:
  const board::Board& board_;
  const model::Model& robot_;
  const StateHistory& history_;
  Eigen::Isometry3d mount_error_;
  double exposure_delay_s_;
  model::FrameIndex camera_frame_;
  RgbdRenderer renderer_;
  model::Data data_;
};

}  // namespace ius::perception
