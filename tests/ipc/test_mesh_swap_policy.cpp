#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "ipc/mesh_swap_policy.hpp"

using ius::ipc::decideMeshSwap;
using ius::ipc::MeshSwapInput;
using ius::ipc::MeshSwapReason;

TEST_CASE("mesh swap: the first mesh and free space always swap", "[ipc][swap]") {
  MeshSwapInput input;
  input.has_current_mesh = false;
  input.in_contact = true;
  auto decision = decideMeshSwap(input);
  CHECK(decision.swap);
  CHECK(decision.reason == MeshSwapReason::kFirstMesh);

  input.has_current_mesh = true;
  input.in_contact = false;
  input.distance_current_m = 0.0;
  input.distance_candidate_m = 0.5;  // a big jump does not matter out of contact
  decision = decideMeshSwap(input);
  CHECK(decision.swap);
  CHECK(decision.reason == MeshSwapReason::kNotInContact);
  CHECK(decision.distance_change_m == Approx(0.5));
}

TEST_CASE("mesh swap: in contact only a continuous change swaps", "[ipc][swap]") {
  MeshSwapInput input;
  input.has_current_mesh = true;
  input.in_contact = true;
  input.max_distance_change_m = 0.001;
  // Sweep the change across the bound on both sides: swap iff |change| <= bound.
  for (double change = -0.003; change <= 0.003; change += 0.00025) {
    input.distance_current_m = -0.004;
    input.distance_candidate_m = -0.004 + change;
    const auto decision = decideMeshSwap(input);
    const double actual = *input.distance_candidate_m - *input.distance_current_m;
    CHECK(decision.distance_change_m == Approx(actual));
    CHECK(decision.swap == (std::abs(actual) <= input.max_distance_change_m));
    CHECK(decision.reason ==
          (decision.swap ? MeshSwapReason::kContinuousInContact : MeshSwapReason::kJumpInContact));
  }
}

TEST_CASE("mesh swap: in contact an unknown distance or a bad bound defers", "[ipc][swap]") {
  MeshSwapInput input;
  input.has_current_mesh = true;
  input.in_contact = true;
  input.distance_current_m = 0.0;
  auto decision = decideMeshSwap(input);  // candidate distance missing
  CHECK_FALSE(decision.swap);
  CHECK(decision.reason == MeshSwapReason::kDistanceUnknown);
  input.distance_candidate_m = std::numeric_limits<double>::quiet_NaN();
  CHECK(decideMeshSwap(input).reason == MeshSwapReason::kDistanceUnknown);
  CHECK_FALSE(decideMeshSwap(input).swap);
  input.distance_candidate_m = 0.0;
  input.max_distance_change_m = -1.0;
  decision = decideMeshSwap(input);
  CHECK_FALSE(decision.swap);
  CHECK(decision.reason == MeshSwapReason::kBadBound);
  input.max_distance_change_m = std::numeric_limits<double>::infinity();
  CHECK(decideMeshSwap(input).reason == MeshSwapReason::kBadBound);
}
