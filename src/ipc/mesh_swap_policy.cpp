#include "ipc/mesh_swap_policy.hpp"

#include <cmath>

namespace ius::ipc {

MeshSwapDecision decideMeshSwap(const MeshSwapInput& input) noexcept {
  MeshSwapDecision decision;
  const bool both_known = input.distance_current_m && input.distance_candidate_m &&
                          std::isfinite(*input.distance_current_m) &&
                          std::isfinite(*input.distance_candidate_m);
  if (both_known)
    decision.distance_change_m = *input.distance_candidate_m - *input.distance_current_m;

  if (!input.has_current_mesh) {
    decision.swap = true;
    decision.reason = MeshSwapReason::kFirstMesh;
  } else if (!input.in_contact) {
    decision.swap = true;
    decision.reason = MeshSwapReason::kNotInContact;
  } else if (!std::isfinite(input.max_distance_change_m) || input.max_distance_change_m < 0.0) {
    decision.reason = MeshSwapReason::kBadBound;
  } else if (!both_known) {
    decision.reason = MeshSwapReason::kDistanceUnknown;
  } else if (std::abs(decision.distance_change_m) <= input.max_distance_change_m) {
    decision.swap = true;
    decision.reason = MeshSwapReason::kContinuousInContact;
  } else {
    decision.reason = MeshSwapReason::kJumpInContact;
  }
  return decision;
}

const char* toString(MeshSwapReason reason) noexcept {
  switch (reason) {
    case MeshSwapReason::kFirstMesh:
      return "first_mesh";
    case MeshSwapReason::kNotInContact:
      return "not_in_contact";
    case MeshSwapReason::kContinuousInContact:
      return "continuous_in_contact";
    case MeshSwapReason::kJumpInContact:
      return "jump_in_contact";
    case MeshSwapReason::kDistanceUnknown:
      return "distance_unknown";
    case MeshSwapReason::kBadBound:
      return "bad_bound";
  }
  return "unknown";
}

}  // namespace ius::ipc
