// The image-guided contact step function against hand-computed sequences: it ramps by step_m
// per image while the measure is below the threshold, holds once it is reached, backs off one
// step and fails on the force, fails at max_depth_m, stays final after either, and holds d_d
// on an image taken before the probe settled (the force still checked).
#include <catch2/catch.hpp>

#include "ultrasound/contact/image_guided_contact.hpp"

using namespace ius::ultrasound;

namespace {
ius::board::UsContact params() {
  ius::board::UsContact p;
  p.confidence_threshold = 0.9;
  p.step_m = 2.5e-4;
  p.max_depth_m = 1.0e-3;
  p.force_max_n = 2.0;
  return p;
}
}  // namespace

TEST_CASE("contact ramps down by one step per image below the threshold then holds") {
  ContactState s;
  s.d_d = 1.0e-3;
  for (int k = 1; k <= 4; ++k) {
    s = stepContact(params(), s, {0.5, 0.1});
    REQUIRE(s.phase == ContactPhase::kRamping);
    REQUIRE(s.d_d == Approx(1.0e-3 - k * 2.5e-4).margin(1e-12));
  }
  s = stepContact(params(), s, {0.95, 0.5});
  REQUIRE(s.phase == ContactPhase::kReached);
  REQUIRE(s.failure == ContactFailure::kNone);
  REQUIRE(s.d_d == Approx(0.0).margin(1e-12));
  s = stepContact(params(), s, {0.1, 0.5});  // final: a worse image later does not move it
  REQUIRE(s.phase == ContactPhase::kReached);
  REQUIRE(s.d_d == Approx(0.0).margin(1e-12));
}

TEST_CASE("contact fails at the maximum depth and holds there") {
  ContactState s;
  s.d_d = -0.75e-3;
  s = stepContact(params(), s, {0.5, 0.5});
  REQUIRE(s.phase == ContactPhase::kRamping);
  REQUIRE(s.d_d == Approx(-1.0e-3));
  s = stepContact(params(), s, {0.5, 0.5});
  REQUIRE(s.phase == ContactPhase::kFailed);
  REQUIRE(s.failure == ContactFailure::kMaxDepth);
  REQUIRE(s.d_d == Approx(-1.0e-3));
}

TEST_CASE("contact fails on the force before looking at the image and backs off one step") {
  ContactState s;
  s.d_d = -0.5e-3;
  s = stepContact(params(), s, {0.99, 2.0});
  REQUIRE(s.phase == ContactPhase::kFailed);
  REQUIRE(s.failure == ContactFailure::kMaxForce);
  REQUIRE(s.d_d == Approx(-0.25e-3));
  const ContactState again = stepContact(params(), s, {0.99, 0.0});
  REQUIRE(again.phase == ContactPhase::kFailed);
  REQUIRE(again.d_d == s.d_d);
}

TEST_CASE("an image taken before the probe settled holds d_d but still checks the force") {
  ContactState s;
  s.d_d = 0.0;
  ContactState held = stepContact(params(), s, {0.99, 0.5, false});
  REQUIRE(held.phase == ContactPhase::kRamping);
  REQUIRE(held.d_d == 0.0);
  held = stepContact(params(), s, {0.1, 0.5, false});
  REQUIRE(held.phase == ContactPhase::kRamping);
  REQUIRE(held.d_d == 0.0);
  const ContactState failed = stepContact(params(), s, {0.1, 2.5, false});
  REQUIRE(failed.phase == ContactPhase::kFailed);
  REQUIRE(failed.failure == ContactFailure::kMaxForce);
}
