#pragma once
// Joint moves timed so that ius-control's move check (ControlCore::checkMove) accepts them: one
// timing for every client that moves the arm (ius-perception's live orbit, ius run's approach
// and park), beside the check it mirrors.
//
// The check takes the smoothstep over T from the measured start: peak joint velocity
// 1.5 |dq| / T, peak acceleration 6 |dq| / T^2 and the probe_tcp's peak speed against the limit
// at each sample's place (safety::probeSpeedLimitAt: the free-space speed away from the tissue
// box), each within kMovePlanningMargin (80 %) of the board's watches. planMoveDuration picks the
// shortest T that keeps all three within `margin` of those 80 % (probe speed sampled more finely
// than the check does, with the planners' extra clearance), rounded up to 10 ms.
#include <string>

#include "board/board.hpp"
#include "control/model/model.hpp"

namespace ius::core {

struct MoveTiming {
  double check_fraction = 0.8;  // ControlCore::kMovePlanningMargin
  // Plan at this share of what the check allows. The check samples the probe speed at u = k/16,
  // a subset of the planner's k/64 from the same (rested) start, so the share is all margin.
  double margin = 0.95;
  double min_duration_s = 0.3;
};

// The shortest duration of the smoothstep from `from` to `to` that ius-control accepts with the
// margin. Throws std::invalid_argument naming the joint if a limit of the board is not positive.
double planMoveDuration(const model::Model& robot, const board::Limits& limits,
                        const model::JointVector& from, const model::JointVector& to,
                        const MoveTiming& timing = {});

// The command line: `move_joints q1 .. q7 T`.
std::string moveJointsLine(const model::JointVector& q, double duration_s);

}  // namespace ius::core
