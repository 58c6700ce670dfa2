// Image-guided contact in the lockstep closed loop (issue 12 item 4): the MuJoCo plant with the
// Winkler tissue, the control core, and the B-mode simulator imaging the same phantom from the
// plant's true probe pose (coupling per line from that pose against the phantom's surface).
// Every frame_period_s the image's central echo fraction (contact_measure.hpp; the mean central
// confidence is computed beside it and reported) and the monitored normal force go through
// stepContact, whose d_d is commanded with `contact d_d`, until it reaches or fails. On the
// plane and on the brain dome it reaches the threshold with the force below force_max_n at
// every cycle (the safety's contact limit never approached), the central lines coupled and the
// chosen depth between the gel film's reach and max_depth_m; with an unreachable threshold it stops
// at max_depth_m and says so; with a low force limit it stops on the force and backs off.
#include <catch2/catch.hpp>

#include <cstdio>

#include "../us_test_support.hpp"
#include "sim/procedure/closed_loop_rig.hpp"
#include "ultrasound/bmode/bmode_simulator.hpp"
#include "ultrasound/confidence/confidence_map.hpp"
#include "ultrasound/contact/contact_measure.hpp"
#include "ultrasound/contact/image_guided_contact.hpp"

namespace {

using namespace ius;
using ultrasound::ContactFailure;
using ultrasound::ContactPhase;

constexpr double kStartHeight = 0.004;
constexpr double kRampStart = 0.001;
constexpr double kSettled = 2.0e-5;  // |rho_d - d_d| once the setpoint has arrived

struct ContactRun {
  ultrasound::ContactState state;
  int frames = 0;
  double chosen_d_d = 0.0;
  double force_at_end_n = 0.0;
  double max_force_n = 0.0;  // monitored, over every cycle
  double echo_fraction = 0.0;
  double confidence = 0.0;  // mean central Karamalis confidence, beside the deciding measure
  double central_coupling = 0.0;
};

ContactRun runContact(procedure::Phantom shape, const board::UsContact& params) {
  procedure::RigOptions options;
  options.phantom = shape;
  options.start_height_m = kStartHeight;
  options.bring_up = false;
  procedure::ClosedLoopRig rig(options);
  // Where the rig put the phantom: its start point kStartHeight under the face (the arm has not
  // moved yet: the core is latched `restarted`, brakes on).
  const Eigen::Vector3d tcp0 = rig.plant().state().probe_tcp.translation();
  board::UsPhantom description;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  if (shape == procedure::Phantom::kPlane) {
    description = ustest::gelatineSlab(0.06);
    start = Eigen::Vector3d(0, 0, 0.06);
  } else {
    description = board::loadUsPhantom(ustest::simBoard().ultrasound->phantom_file);
    // The rig builds its dome from the default parameters: the phantom file must describe it.
    const geometry::BrainDomeParams rig_dome;
    REQUIRE(description.length_m == rig_dome.length);
    REQUIRE(description.width_m == rig_dome.width);
    REQUIRE(description.height_m == rig_dome.height);
    REQUIRE(description.cap_cut == rig_dome.cap_cut);
    REQUIRE(description.sulcus_depth_m == rig_dome.sulcus_depth);
    REQUIRE(description.gyrus_wavelength_m == rig_dome.gyrus_wavelength);
    REQUIRE(description.dome_seed == rig_dome.seed);
    start = geometry::BrainDome().levelCrown();
  }
  description.base_T_phantom.xyz = tcp0 - Eigen::Vector3d(0, 0, kStartHeight) - start;
  description.base_T_phantom.rpy.setZero();
  const ultrasound::Phantom phantom(description);
  rig.bringUp();

  const board::Ultrasound& us = *ustest::simBoard().ultrasound;
  ultrasound::BmodeSimulator sim(us, phantom);
  ultrasound::ConfidenceMap map(us.confidence, us.display.width, us.display.height);
  const double central = us.confidence.central_fraction;
  const auto cycles_per_frame =
      static_cast<std::int64_t>(std::llround(params.frame_period_s / rig.loop().period()));

  ContactRun run;
  // The ramp starts just above the gel film (kRampStart): the approach from the start height is
  // one move.
  run.state.d_d = kRampStart;
  REQUIRE(rig.contact(run.state.d_d).refusal == runtime::Refusal::kNone);
  ultrasound::UsImage image;
  std::vector<double> coupling;
  std::vector<float> confidence;
  const int max_frames = 400;
  while (run.frames < max_frames) {
    rig.loop().run(cycles_per_frame);
    for (const sim::TraceRow& row : rig.loop().trace()) {
      run.max_force_n = std::max(run.max_force_n, row.monitored_force);
    }
    const sim::TraceRow& last = rig.loop().trace().back();
    const double force = last.monitored_force;
    // Settled: rho_d was at d_d over the whole frame period (the probe had that long to follow).
    const bool settled =
        std::abs(rig.loop().trace().front().rho_desired(2) - run.state.d_d) < kSettled &&
        std::abs(last.rho_desired(2) - run.state.d_d) < kSettled;
    const Eigen::Isometry3d phantom_T_probe =
        phantom.baseTPhantom().inverse() * rig.plant().state().probe_tcp;
    sim.couplingFromPhantom(phantom_T_probe, coupling);
    sim.render(phantom_T_probe, coupling, image, static_cast<std::uint64_t>(run.frames));
    run.echo_fraction = ultrasound::centralEchoFraction(image, central);
    map.compute(image, confidence);
    run.confidence =
        ultrasound::meanCentralConfidence(confidence, image.width, image.height, central);
    const int lo = static_cast<int>((0.5 - 0.5 * central) * sim.lines());
    const int hi = static_cast<int>((0.5 + 0.5 * central) * sim.lines());
    run.central_coupling = 0.0;
    for (int i = lo; i < hi; ++i) run.central_coupling += coupling[i] / (hi - lo);
    run.force_at_end_n = force;
    rig.loop().clearTrace();
    ++run.frames;
    const ultrasound::ContactState next =
        ultrasound::stepContact(params, run.state, {run.echo_fraction, force, settled});
    const bool moved = next.d_d != run.state.d_d;
    run.state = next;
    if (run.state.phase != ContactPhase::kRamping) break;
    if (moved) REQUIRE(rig.contact(run.state.d_d).refusal == runtime::Refusal::kNone);
  }
  run.chosen_d_d = run.state.d_d;
  // Hold a little: the force stays below the limit with the final setpoint.
  if (run.state.failure == ContactFailure::kMaxForce) {
    REQUIRE(rig.contact(run.state.d_d).refusal == runtime::Refusal::kNone);
  }
  rig.loop().run(cycles_per_frame * 4);
  for (const sim::TraceRow& row : rig.loop().trace()) {
    run.max_force_n = std::max(run.max_force_n, row.monitored_force);
  }
  std::printf(
      "image-guided contact on the %s: %s (%s) after %d frames, d_d %.2f mm, force %.2f N (max "
      "%.2f N), echo fraction %.3f, mean central confidence %.3f, central coupling %.2f\n",
      procedure::toString(shape), ultrasound::toString(run.state.phase),
      ultrasound::toString(run.state.failure), run.frames, run.chosen_d_d * 1e3, run.force_at_end_n,
      run.max_force_n, run.echo_fraction, run.confidence, run.central_coupling);
  return run;
}

board::UsContact boardContact() {
  return ustest::simBoard().ultrasound->contact;
}

void requireReached(const ContactRun& run, const board::UsContact& params) {
  REQUIRE(run.state.phase == ContactPhase::kReached);
  CHECK(run.echo_fraction >= params.confidence_threshold);
  CHECK(run.central_coupling > 0.9);
  CHECK(run.max_force_n < params.force_max_n);
  CHECK(run.max_force_n < ustest::simBoard().limits.force.contact_limit_n);
  // No deeper than the first setpoint with the face within the gel film the simulator couples
  // through (its images decide, so the gel film counts as contact).
  CHECK(run.chosen_d_d <= ustest::simBoard().ultrasound->simulation->coupling_gap_m + 1e-9);
  CHECK(run.chosen_d_d >= -params.max_depth_m);
}

}  // namespace

TEST_CASE("Image-guided contact reaches the image threshold on the plane") {
  const board::UsContact params = boardContact();
  requireReached(runContact(procedure::Phantom::kPlane, params), params);
}

TEST_CASE("Image-guided contact reaches the image threshold on the brain dome") {
  const board::UsContact params = boardContact();
  requireReached(runContact(procedure::Phantom::kDome, params), params);
}

TEST_CASE("Image-guided contact stops at the maximum depth when the threshold is out of reach") {
  board::UsContact params = boardContact();
  params.confidence_threshold = 1.5;  // above any echo fraction (at most 1)
  params.max_depth_m = 0.001;
  params.step_m = 5e-4;
  const ContactRun run = runContact(procedure::Phantom::kPlane, params);
  REQUIRE(run.state.phase == ContactPhase::kFailed);
  REQUIRE(run.state.failure == ContactFailure::kMaxDepth);
  CHECK(run.chosen_d_d >= -params.max_depth_m);
  CHECK(run.max_force_n < params.force_max_n);
}

TEST_CASE("Image-guided contact stops on the force limit when the threshold is out of reach") {
  board::UsContact params = boardContact();
  params.confidence_threshold = 1.5;
  params.force_max_n = 0.5;
  const ContactRun run = runContact(procedure::Phantom::kPlane, params);
  REQUIRE(run.state.phase == ContactPhase::kFailed);
  REQUIRE(run.state.failure == ContactFailure::kMaxForce);
  CHECK(run.chosen_d_d >= -params.max_depth_m);
  // The setpoints stop at the force limit; the overshoot of one step stays well under the
  // safety's contact limit.
  CHECK(run.max_force_n < ustest::simBoard().limits.force.contact_limit_n);
}
