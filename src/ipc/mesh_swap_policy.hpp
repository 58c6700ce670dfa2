#pragma once
// When a newly accepted mesh may replace the one the RT loop uses. Swapping the surface under
// a probe in contact makes the distance error jump, and the impedance turns that jump into a
// force step on tissue; so in contact a swap is allowed only if it is continuous: the probe's
// signed distance to the surface changes by at most a bound. Out of contact any good mesh goes.
// Pure function: the caller computes the two distances (surface closest-point query at the
// current probe TCP) and retries deferred meshes on later cycles.
#include <optional>

namespace ius::ipc {

struct MeshSwapInput {
  bool has_current_mesh = false;
  bool in_contact = false;
  std::optional<double> distance_current_m;    // signed distance of the probe point, current mesh
  std::optional<double> distance_candidate_m;  // the same point against the new mesh
  double max_distance_change_m = 0.001;        // in-contact continuity bound
};

enum class MeshSwapReason {
  kFirstMesh,            // nothing to be continuous with
  kNotInContact,         // free space: any good mesh
  kContinuousInContact,  // |delta d| within the bound
  kJumpInContact,        // deferred: |delta d| above the bound
  kDistanceUnknown,      // deferred: a distance is missing or not finite while in contact
  kBadBound,             // deferred: the bound is negative or not finite
};

struct MeshSwapDecision {
  bool swap = false;
  MeshSwapReason reason = MeshSwapReason::kDistanceUnknown;
  double distance_change_m = 0.0;  // candidate - current, when both are known
};

MeshSwapDecision decideMeshSwap(const MeshSwapInput& input) noexcept;

const char* toString(MeshSwapReason reason) noexcept;

}  // namespace ius::ipc
