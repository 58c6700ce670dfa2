#pragma once
// Joint moves through ius-control, timed so that its move check never refuses them, and the
// wait until the arm rests at the target; every robot-state sample read on the way goes into the
// StateHistory (the frames' poses come from it).
//
// The moves are timed by core::planMoveDuration (control/core/move_timing.hpp). Rest: after T,
// every |qdot| below rest_speed and every |q - target| below rest_error for rest_hold_s in a row.
// The move's progress is judged on the controller's clock (sample cycle / control rate), not the
// link's: a simulator that runs slower or faster than the wall clock stretches both alike.
#include <functional>
#include <string>

#include "board/board.hpp"
#include "control/core/move_timing.hpp"
#include "control/model/model.hpp"
#include "perception/live/robot_link.hpp"
#include "perception/live/state_history.hpp"

namespace ius::perception {

using core::moveJointsLine;
using core::MoveTiming;
using core::planMoveDuration;

struct RestOptions {
  double rest_speed_rad_s = 0.01;
  double rest_error_rad = 0.01;
  double rest_hold_s = 0.03;
  double settle_timeout_s = 3.0;  // after T, on the controller's clock
};

struct MoveRecord {
  double duration_s = 0.0;  // the T commanded
  double start_s = 0.0;     // controller time of the newest sample when the move was accepted
  double rest_s = 0.0;      // controller time the rest condition was met
  std::string reply;
};

class ArmMotion {
 public:
  ArmMotion(RobotLink& link, StateHistory& history, const board::Board& board,
            const model::Model& robot, RestOptions rest = {}, MoveTiming timing = {});

  // Reads the channel once (pushing a new sample). Throws RobotLinkError if no new sample came
  // for the link's staleAfterWallS, or the sample reports a safety stop.
  StateSample poll();
  // Polls until a first sample is there (throws RobotLinkError after the stale time).
  StateSample waitForFirstSample();
  // Moves to `target` and waits for rest. Throws std::runtime_error with ius-control's reply if
  // the move is refused (nothing moved), RobotLinkError if the link is lost or the arm does not
  // come to rest (then `hold` is sent, best effort, so the arm is not left moving).
  MoveRecord moveTo(const model::JointVector& target);
  // Lets time pass while polling (e.g. for the camera's exposure).
  void dwell(double dt_s);

  RobotLink& link() { return link_; }
  StateHistory& history() { return history_; }

 private:
  double waitForRest(const model::JointVector& target, double start_s, double duration_s);

  RobotLink& link_;
  StateHistory& history_;
  const board::Board& board_;
  const model::Model& robot_;
  RestOptions rest_;
  MoveTiming timing_;
  double last_new_wall_s_ = -1.0;
};

}  // namespace ius::perception
