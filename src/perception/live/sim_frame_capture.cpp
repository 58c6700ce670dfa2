#include "perception/live/sim_frame_capture.hpp"

#include <stdexcept>

#include "perception/core/pose.hpp"

namespace ius::perception {
namespace {

const board::Camera& cameraOf(const board::Board& board) {
  if (!board.camera) throw std::invalid_argument("board has no sensors.camera section");
  return *board.camera;
}

RenderOptions withThreads(int threads) {
  RenderOptions options;
  options.threads = threads;
  return options;
}

}  // namespace

SimFrameCapture::SimFrameCapture(const SimScene& scene, const board::Board& board,
                                 const model::Model& robot, const StateHistory& history,
                                 Eigen::Isometry3d mount_error, double exposure_delay_s,
                                 int render_threads)
    : board_(board),
      robot_(robot),
      history_(history),
      mount_error_(mount_error),
      exposure_delay_s_(exposure_delay_s),
      camera_frame_(model::frameIndex(robot, "camera")),
      renderer_(scene, intrinsicsFromBoard(cameraOf(board)), noiseFromBoard(cameraOf(board)),
                withThreads(render_threads)) {
  if (camera_frame_ < 0) throw std::invalid_argument("board has no robot.frames.camera");
}

std::optional<RgbdFrame> SimFrameCapture::capture(std::uint64_t seed) {
  const auto newest = history_.newest();
  if (!newest) return std::nullopt;
  const double t = newest->t_s - exposure_delay_s_;
  const auto q = history_.jointsAt(t);
  if (!q) return std::nullopt;
  model::forwardKinematics(robot_, data_, *q);
  const Eigen::Isometry3d true_pose =
      toIsometry(model::framePose(robot_, data_, camera_frame_)) * mount_error_;
  const RenderedFrame r = renderer_.render(true_pose, seed);
  return RgbdFrame{r.color, r.depth, board_.camera->depth_unit_m, t, Eigen::Isometry3d::Identity()};
}

}  // namespace ius::perception
