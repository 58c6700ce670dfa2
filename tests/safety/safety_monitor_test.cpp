#include <cmath>
#include <functional>
#include <string>

#include <Eigen/Geometry>
#include <catch2/catch.hpp>

#include "control/safety/safety_monitor.hpp"
#include "controller/analytic_surfaces.hpp"
#include "controller/test_robot.hpp"
#include "support/alloc_counter.hpp"

using namespace ius;
using namespace ius::safety;

namespace {

// A monitor and a nominal cycle: the probe hangs 5 mm above a plane, holding gravity.
struct Rig {
  SafetyModel model = makeSafetyModel(testing::simBoard(), testing::simModel());
  SafetyData data;
  SafetyInput input;
  testing::AnalyticPlane plane;
  surface::SurfacePoint point;
  model::Data reference;
  model::Transform tcp;

  Rig() {
    initSafetyData(model, data);
    input.q = testing::homePosture();
    model::forwardKinematics(model.robot, reference, input.q);
    tcp = model::framePose(model.robot, reference, model.tcp_frame);
    input.tau_command = model::computeGravity(model.robot, reference);
    input.time_s = 1.0;
    input.stamps = {1.0, 1.0, 1.0, 1.0, 1.0};
    input.ft_valid = true;
    input.surface_mode = true;
    setPlane(tcp.translation - Vector3(0, 0, 0.005), Eigen::Matrix3d::Identity());
  }
  void setPlane(const Vector3& origin, const Eigen::Matrix3d& frame) {
    plane.origin = origin;
    plane.frame = frame;
    point = plane.query(tcp.translation);
    input.surface_point = &point;
  }
  SafetyOutput step() {
    SafetyOutput out;
    safetyStep(model, data, input, out);
    ++input.cycle;
    input.time_s += model.period_s;
    input.q += input.qdot * model.period_s;  // consistent feedback: the joints move as they say
    input.stamps = {input.time_s, input.time_s, input.time_s, input.time_s, input.time_s};
    return out;
  }
  bool logged(Watch watch) const {
    for (std::size_t i = 0; i < data.log.size(); ++i)
      if (data.log[i].watch == watch) return true;
    return false;
  }
};

struct WatchCase {
  const char* name;
  Watch watch;
  SafetyState state;
  std::function<void(Rig&)> provoke;
};

}  // namespace

TEST_CASE("a nominal cycle passes the command through and records nothing") {
  Rig rig;
  for (int i = 0; i < 5; ++i) {
    const SafetyOutput out = rig.step();
    CHECK(out.state == SafetyState::kNormal);
    CHECK(out.torque_enabled);
    CHECK(out.tau == rig.input.tau_command);
  }
  CHECK(rig.data.log.size() == 0);
}

TEST_CASE("each watch trips with its reaction, and the event names cycle, value and limit") {
  const std::vector<WatchCase> cases = {
      {"contact force", Watch::kContactForce, SafetyState::kRetreat,
       [](Rig& r) { r.input.force = Vector3(0, 0, 3.5); }},
      {"total force", Watch::kTotalForce, SafetyState::kRetreat,
       [](Rig& r) { r.input.force = Vector3(4.5, 3.0, 0.0); }},
      {"probe speed", Watch::kProbeSpeed, SafetyState::kStop1,
       [](Rig& r) { r.input.qdot(0) = 1.0; }},  // 0.3 m/s: above the free-space speed too
      {"joint position with braking distance", Watch::kJointPosition, SafetyState::kStop1,
       [](Rig& r) {
         r.input.q(6) = 2.8;  // inside the range, but braking from 2 rad/s ends beyond 2.8973
         r.input.qdot(6) = 2.0;
       }},
      {"joint velocity", Watch::kJointVelocity, SafetyState::kStop1,
       [](Rig& r) { r.input.qdot(6) = 3.0; }},
      {"workspace", Watch::kWorkspace, SafetyState::kStop1,
       [](Rig& r) { r.model.limits.workspace_max.z() = r.tcp.translation.z() - 0.01; }},
      {"keep-out plane", Watch::kKeepOut, SafetyState::kStop1,
       [](Rig& r) { r.model.limits.keep_out.point.z() = r.tcp.translation.z() - 0.005; }},
      {"penetration", Watch::kPenetration, SafetyState::kRetreat,
       [](Rig& r) {
         r.setPlane(r.tcp.translation + Vector3(0, 0, 0.02), Eigen::Matrix3d::Identity());
       }},
      {"orientation", Watch::kOrientation, SafetyState::kStop1,
       [](Rig& r) {
         r.setPlane(r.tcp.translation - Vector3(0, 0, 0.005),
                    Eigen::AngleAxisd(0.5, Vector3::UnitX()).toRotationMatrix());
       }},
      {"joints age", Watch::kJointsAge, SafetyState::kStop0,
       [](Rig& r) {
         r.input.stamps.joints_s = r.input.time_s - 0.01;
         r.input.stamps.joints_newest_s = r.input.time_s - 0.01;
       }},
      {"one joint lost", Watch::kJointLost, SafetyState::kStop1,
       [](Rig& r) { r.input.stamps.joints_s = r.input.time_s - 0.01; }},
      {"F/T age", Watch::kFtAge, SafetyState::kStop1,
       [](Rig& r) { r.input.stamps.ft_s = r.input.time_s - 0.01; }},
      {"mesh age", Watch::kMeshAge, SafetyState::kStop1,
       [](Rig& r) {
         r.model.limits.input_age_s.mesh = 0.1;
         r.input.stamps.mesh_s = r.input.time_s - 0.5;
       }},
      {"command age", Watch::kCommandAge, SafetyState::kStop1,
       [](Rig& r) { r.input.stamps.command_s = r.input.time_s - 1.0; }},
      {"non-finite input", Watch::kNonFinite, SafetyState::kStop0,
       [](Rig& r) { r.input.qdot(2) = std::nan(""); }},
  };
  for (const WatchCase& c : cases) {
    INFO(c.name);
    Rig rig;
    rig.step();
    c.provoke(rig);
    const std::int64_t cycle = rig.input.cycle;
    SafetyOutput out;
    safetyStep(rig.model, rig.data, rig.input, out);
    CHECK(out.state == c.state);
    CHECK(rig.data.cause == c.watch);
    REQUIRE(rig.logged(c.watch));
    const Event& event = rig.data.log.newest();
    CHECK(event.cycle == cycle);
    if (c.watch != Watch::kNonFinite) CHECK(event.value != event.limit);
    if (c.state == SafetyState::kStop0) {
      CHECK_FALSE(out.torque_enabled);
      CHECK(out.tau.isZero());
    }
  }
}

TEST_CASE("the probe may move at the free-space speed only away from the tissue box") {
  // Joint 1 at 0.3 rad/s swings the probe tip, 0.31 m from its axis, at about 0.09 m/s: above
  // the 0.05 m/s near the tissue, below the 0.15 m/s away from it.
  auto run = [](const std::function<void(Rig&)>& place) {
    Rig rig;
    REQUIRE(rig.model.limits.free_space.enabled);
    place(rig);
    rig.step();
    rig.input.qdot(0) = 0.3;
    for (int i = 0; i < 5; ++i) rig.step();
    const bool tripped = rig.logged(Watch::kProbeSpeed);
    return std::pair{tripped, tripped ? rig.data.log.newest().limit : 0.0};
  };
  const auto far = run([](Rig& r) {
    r.model.limits.free_space.tissue_min = r.tcp.translation + Vector3(0.2, -0.05, -0.4);
    r.model.limits.free_space.tissue_max = r.tcp.translation + Vector3(0.35, 0.05, -0.3);
  });
  CHECK_FALSE(far.first);
  // The tip 30 mm above the box: within the 50 mm clearance.
  const auto near = run([](Rig& r) {
    r.model.limits.free_space.tissue_min = r.tcp.translation + Vector3(-0.05, -0.05, -0.1);
    r.model.limits.free_space.tissue_max = r.tcp.translation + Vector3(0.05, 0.05, -0.03);
  });
  CHECK(near.first);
  CHECK(near.second == Approx(0.05));  // the event names the near-tissue limit
  // The camera near the box is enough, wherever the tip is.
  const auto camera_near = run([](Rig& r) {
    model::Data data;
    model::forwardKinematics(r.model.robot, data, r.input.q);
    const Vector3 camera = model::framePose(r.model.robot, data, r.model.camera_frame).translation;
    r.model.limits.free_space.tissue_min = camera + Vector3(0.01, -0.02, -0.02);
    r.model.limits.free_space.tissue_max = camera + Vector3(0.05, 0.02, 0.02);
  });
  CHECK(camera_near.first);
  // Without the zone the near limit holds everywhere.
  const auto plain = run([](Rig& r) { r.model.limits.free_space.enabled = false; });
  CHECK(plain.first);
}

TEST_CASE("the contact-force warning at 2 N only warns, once per crossing") {
  Rig rig;
  rig.input.force = Vector3(0, 0, 2.5);
  for (int i = 0; i < 10; ++i) {
    const SafetyOutput out = rig.step();
    CHECK(out.warning);
    CHECK(out.state == SafetyState::kNormal);
    CHECK(out.normal_force == Approx(2.5));
  }
  REQUIRE(rig.data.log.size() == 1);
  CHECK(rig.data.log[0].watch == Watch::kContactForceWarn);
  CHECK(rig.data.log[0].value == Approx(2.5));
  CHECK(rig.data.log[0].limit == Approx(2.0));
  rig.input.force.setZero();
  CHECK_FALSE(rig.step().warning);
  rig.input.force = Vector3(0, 0, 2.5);
  rig.step();
  CHECK(rig.data.log.size() == 2);
}

TEST_CASE("commanded torque beyond the limit is clamped without latching") {
  Rig rig;
  rig.input.tau_command(4) = 20.0;
  SafetyOutput out = rig.step();
  CHECK(out.clamped);
  CHECK(out.state == SafetyState::kNormal);
  CHECK(out.tau(4) == Approx(12.0));
  CHECK(rig.data.log.newest().watch == Watch::kJointTorque);
  CHECK(rig.data.log.newest().index == 4);
  rig.input.tau_command(4) = 1.0;
  out = rig.step();
  CHECK_FALSE(out.clamped);
  CHECK(out.tau(4) == 1.0);
}

TEST_CASE("overruns stop only after more than overrun_cycles_max in a row") {
  Rig rig;
  rig.input.overrun = true;
  for (int i = 0; i < rig.model.limits.overrun_cycles_max; ++i) {
    CHECK(rig.step().state == SafetyState::kNormal);
  }
  const SafetyOutput out = rig.step();
  CHECK(out.state == SafetyState::kStop0);
  CHECK_FALSE(out.torque_enabled);
  CHECK(rig.data.log.newest().watch == Watch::kOverrun);
}

TEST_CASE("the reflex retreat pulls the probe back along the normal, holding orientation") {
  Rig rig;
  rig.step();
  rig.input.force = Vector3(0, 0, 3.5);
  SafetyOutput out = rig.step();
  REQUIRE(out.state == SafetyState::kRetreat);
  CHECK((rig.data.retreat_target - (rig.tcp.translation + Vector3(0, 0, 0.01))).norm() < 1e-12);
  // The override ramps at the board's torque rate; once ramped (the probe at rest) it is
  // g + J_v^T D v_pull, v_pull = K / D (target - p) capped at the retreat speed.
  const double max_step = rig.model.limits.joints.torque_rate_max_nm_per_s * rig.model.period_s;
  JointVector previous = out.tau;
  rig.input.force.setZero();  // the latch holds after the force is gone
  for (int i = 0; i < 50; ++i) {
    out = rig.step();
    CHECK((out.tau - previous).cwiseAbs().maxCoeff() <= max_step + 1e-12);
    previous = out.tau;
    CHECK(out.state == SafetyState::kRetreat);
  }
  model::Jacobian j;
  model::frameJacobian(rig.model.robot, rig.reference, rig.model.tcp_frame, j);
  const double pull_speed = std::min(0.01 * rig.model.retreat_stiffness / rig.model.retreat_damping,
                                     rig.model.retreat_speed_m_s);
  const JointVector expected =
      model::computeGravity(rig.model.robot, rig.reference) +
      j.topRows<3>().transpose() * Vector3(0, 0, rig.model.retreat_damping * pull_speed);
  CHECK((out.tau - expected).norm() < 1e-9);
  // An explicit reset returns control to the controller and is logged.
  safetyReset(rig.data, rig.input.cycle);
  CHECK(rig.data.log.newest().watch == Watch::kReset);
  out = rig.step();
  CHECK(out.state == SafetyState::kNormal);
  CHECK(out.tau == rig.input.tau_command);
}

TEST_CASE(
    "shared kinematics for this q give the monitor's own result, for another q they are ignored") {
  // Three monitors through the same retreat while the arm moves: one computes its own kinematics,
  // one is given this cycle's, one is given a stale set (another q).
  Rig own, shared, stale;
  model::Data cycle_kinematics;
  model::Data stale_kinematics;
  model::forwardKinematics(stale.model.robot, stale_kinematics, testing::homePosture() * 0.5);
  model::computeGravity(stale.model.robot, stale_kinematics);
  shared.input.kinematics = &cycle_kinematics;
  stale.input.kinematics = &stale_kinematics;
  for (int cycle = 0; cycle < 60; ++cycle) {
    const double t = cycle * own.model.period_s;
    JointVector q = testing::homePosture();
    q(1) += 0.01 * std::sin(5.0 * t);
    q(3) -= 0.01 * std::sin(4.0 * t);
    JointVector qdot = JointVector::Zero();
    qdot(1) = 0.05 * std::cos(5.0 * t);
    qdot(3) = -0.04 * std::cos(4.0 * t);
    model::forwardKinematics(shared.model.robot, cycle_kinematics, q);
    model::computeGravity(shared.model.robot, cycle_kinematics);
    std::array<SafetyOutput, 3> out;
    int k = 0;
    for (Rig* rig : {&own, &shared, &stale}) {
      rig->input.q = q;
      rig->input.qdot = qdot;
      rig->input.force = cycle >= 10 ? Vector3(0, 0, 3.5) : Vector3::Zero();  // retreat at 10
      out[static_cast<std::size_t>(k++)] = rig->step();
    }
    REQUIRE(out[1].tau == out[0].tau);
    REQUIRE(out[2].tau == out[0].tau);
    REQUIRE(out[1].state == out[0].state);
    REQUIRE(shared.data.tcp_pose.translation == own.data.tcp_pose.translation);
  }
  CHECK(own.data.state == SafetyState::kRetreat);
  CHECK(own.data.log.size() == shared.data.log.size());
}

TEST_CASE("a category-1 stop damps for stop1_duration, then turns the torque off") {
  Rig rig;
  rig.input.qdot(6) = 3.0;  // over the velocity limit
  SafetyOutput out = rig.step();
  REQUIRE(out.state == SafetyState::kStop1);
  rig.input.qdot(6) = 0.5;  // slowing down: still latched
  const double duration = rig.model.limits.stop1_duration_s;
  int cycles = 1;
  JointVector damping_torque = out.tau;
  for (; cycles < 10000; ++cycles) {
    out = rig.step();
    CHECK(out.state == SafetyState::kStop1);
    if (!out.torque_enabled) break;
    damping_torque = out.tau;
  }
  // While damping, the braking torque opposes the motion of joint 6.
  const JointVector g = model::computeGravity(rig.model.robot, rig.reference);
  CHECK(damping_torque(6) - g(6) == Approx(-rig.model.joint_damping(6) * 0.5).margin(1e-9));
  CHECK(cycles == Approx(duration / rig.model.period_s).margin(2));
  CHECK_FALSE(out.torque_enabled);
  CHECK(out.tau.isZero());
  CHECK(rig.step().state == SafetyState::kStop1);  // latched
}

TEST_CASE("faults only escalate, latch until reset, and re-trip if the cause persists") {
  Rig rig;
  rig.input.force = Vector3(0, 0, 3.5);
  CHECK(rig.step().state == SafetyState::kRetreat);
  rig.input.stamps.joints_s = rig.input.time_s - 1.0;  // every joint stale
  rig.input.stamps.joints_newest_s = rig.input.time_s - 1.0;
  SafetyOutput out;
  safetyStep(rig.model, rig.data, rig.input, out);
  CHECK(out.state == SafetyState::kStop0);
  rig.input.force.setZero();
  rig.input.cycle++;
  rig.input.time_s += 0.001;
  rig.input.stamps = {rig.input.time_s, rig.input.time_s, rig.input.time_s, rig.input.time_s,
                      rig.input.time_s};
  CHECK(rig.step().state == SafetyState::kStop0);  // causes gone, still latched
  safetyReset(rig.data, rig.input.cycle);
  CHECK(rig.step().state == SafetyState::kNormal);
  rig.input.force = Vector3(0, 0, 3.5);
  CHECK(rig.step().state == SafetyState::kRetreat);
}

TEST_CASE("the monitor allocates nothing, tripping or not, and the log keeps the newest") {
  Rig rig;
  std::size_t allocations = ius::testing::countAllocations([&] {
    for (int i = 0; i < 600; ++i) {
      rig.input.force = Vector3(0, 0, i % 2 == 0 ? 2.5 : 0.0);  // 300 warning crossings
      rig.step();
    }
    rig.input.force = Vector3(0, 0, 3.5);
    for (int i = 0; i < 20; ++i) rig.step();
    safetyReset(rig.data, rig.input.cycle);
  });
  CHECK(allocations == 0);
  CHECK(rig.data.log.size() == EventLog::kCapacity);
  CHECK(rig.data.log.dropped() > 0);
  CHECK(rig.data.log.newest().watch == Watch::kReset);
}

TEST_CASE("bad limits are refused at start-up by field name") {
  board::Board board = testing::simBoard();
  board.limits.force.contact_limit_n = 1.0;  // below the warning level
  CHECK_THROWS_WITH(makeSafetyModel(board, testing::simModel()),
                    Catch::Contains("limits.force.contact_limit_n"));
  board = testing::simBoard();
  board.limits.joints.braking_decel(2) = 0.0;
  CHECK_THROWS_WITH(makeSafetyModel(board, testing::simModel()),
                    Catch::Contains("braking_decel[2]"));
}

// Issue 10 item 6: a stale or saturated reading must not switch force monitoring off.
TEST_CASE("a stale F/T reading with 10 N is an F/T-age event, not a silent skip") {
  Rig rig;
  rig.input.ft_expected = true;
  rig.step();
  rig.input.ft_valid = false;  // the driver marks the reading stale
  rig.input.force = Vector3(0, 0, 10.0);
  rig.input.stamps.ft_s = rig.input.time_s - 0.5;
  SafetyOutput out;
  safetyStep(rig.model, rig.data, rig.input, out);
  CHECK(out.state == SafetyState::kStop1);
  CHECK(rig.data.cause == Watch::kFtAge);
  CHECK(rig.data.log.newest().value == Approx(0.5));
}

TEST_CASE("a saturated F/T reading is a force-limit event with the reading as its value") {
  Rig rig;
  rig.input.ft_expected = true;
  rig.step();
  rig.input.ft_valid = false;
  rig.input.ft_saturated = true;
  rig.input.force = Vector3(0, 0, 145.0);
  SafetyOutput out;
  safetyStep(rig.model, rig.data, rig.input, out);
  CHECK(out.state == SafetyState::kRetreat);
  CHECK(rig.data.cause == Watch::kFtSaturated);
  CHECK(rig.data.log.newest().value == Approx(145.0));
}

TEST_CASE("an F/T sensor that never answers trips its age watch counted from the first cycle") {
  Rig rig;
  rig.input.ft_expected = true;
  rig.input.ft_valid = false;
  SafetyOutput out;
  int cycles = 0;
  while (out.state == SafetyState::kNormal && cycles < 100) {
    rig.input.stamps.ft_s = 0.0;  // never received
    safetyStep(rig.model, rig.data, rig.input, out);
    rig.input.time_s += rig.model.period_s;
    rig.input.stamps.joints_s = rig.input.stamps.joints_newest_s = rig.input.time_s;
    rig.input.stamps.command_s = rig.input.stamps.mesh_s = rig.input.time_s;
    ++cycles;
  }
  CHECK(rig.data.cause == Watch::kFtAge);
  // The board's F/T age limit is 5 ms: the watch fires on the first cycle past it, not at once.
  CHECK(cycles == 7);
}

TEST_CASE("command and mesh age are watched in surface mode only") {
  Rig rig;
  rig.input.surface_mode = false;
  rig.model.limits.input_age_s.mesh = 0.1;
  rig.step();
  rig.input.stamps.command_s = rig.input.time_s - 0.6;  // the limit is 0.5 s
  rig.input.stamps.mesh_s = rig.input.time_s - 0.6;     // and 0.1 s here
  SafetyOutput out;
  safetyStep(rig.model, rig.data, rig.input, out);
  CHECK(out.state == SafetyState::kNormal);
  rig.input.surface_mode = true;
  safetyStep(rig.model, rig.data, rig.input, out);
  CHECK(out.state == SafetyState::kStop1);
  CHECK((rig.data.cause == Watch::kCommandAge || rig.data.cause == Watch::kMeshAge));
}

TEST_CASE("an operator stop is a category-1 stop: damped, then torque off, latched until reset") {
  Rig rig;
  rig.input.surface_mode = false;
  rig.step();
  rig.input.operator_stop = true;
  SafetyOutput out = rig.step();
  rig.input.operator_stop = false;
  CHECK(out.state == SafetyState::kStop1);
  CHECK(rig.data.cause == Watch::kOperatorStop);
  CHECK(out.torque_enabled);  // the braking phase
  const int braking_cycles =
      static_cast<int>(rig.model.limits.stop1_duration_s / rig.model.period_s);
  for (int i = 0; i < braking_cycles + 2; ++i) out = rig.step();
  CHECK_FALSE(out.torque_enabled);
  CHECK(out.tau.isZero());
  CHECK(out.state == SafetyState::kStop1);  // still latched with nothing violated
  safetyReset(rig.data, rig.input.cycle);
  out = rig.step();
  CHECK(out.state == SafetyState::kNormal);
  CHECK(out.torque_enabled);
}

TEST_CASE("a stuck encoder (position frozen while the joint reports motion) is a category-0 stop") {
  Rig rig;
  rig.input.surface_mode = false;
  rig.input.qdot(6) = 0.2;
  SafetyOutput out;
  for (int i = 0; i < 3 * kFeedbackWindowCycles; ++i) out = rig.step();  // honest motion
  CHECK(out.state == SafetyState::kNormal);
  const JointVector stuck = rig.input.q;
  int cycles = 0;
  while (out.state == SafetyState::kNormal && cycles < 3 * kFeedbackWindowCycles) {
    out = rig.step();
    rig.input.q = stuck;  // the encoder no longer follows
    ++cycles;
  }
  CHECK(out.state == SafetyState::kStop0);
  CHECK(rig.data.cause == Watch::kJointFeedback);
  CHECK(rig.data.log.newest().index == 6);
  CHECK(cycles <= 2 * kFeedbackWindowCycles);
}

TEST_CASE("a watch dithering at its threshold after the latch never pushes the cause out") {
  // ft_bias_jump_contact: a 5 N bias jump leaves the measured total force on its 5 N limit after
  // the retreat, where the sensor's noise crosses it every few cycles.
  Rig rig;
  rig.input.force = Vector3(0, 0, 5.5);  // in contact: warn, contact limit and total at once
  const std::int64_t latch_cycle = rig.input.cycle;
  CHECK(rig.step().state == SafetyState::kRetreat);
  for (int i = 0; i < 4 * static_cast<int>(EventLog::kCapacity); ++i) {
    rig.input.force = Vector3(0, 0, i % 2 == 0 ? 4.99 : 5.01);
    CHECK(rig.step().state == SafetyState::kRetreat);
  }
  CHECK(rig.data.log.dropped() == 0);
  CHECK(rig.data.log.size() == 3);
  for (Watch watch : {Watch::kContactForceWarn, Watch::kContactForce, Watch::kTotalForce}) {
    CHECK(rig.logged(watch));
  }
  CHECK(rig.data.log[0].cycle == latch_cycle);
  CHECK(rig.data.repeat_crossings == 2 * EventLog::kCapacity);

  // An escalation while latched is still logged, and after a reset every crossing is again.
  rig.input.operator_stop = true;
  CHECK(rig.step().state == SafetyState::kStop1);
  CHECK(rig.data.log.newest().watch == Watch::kOperatorStop);
  rig.input.operator_stop = false;
  rig.input.force.setZero();
  rig.step();
  safetyReset(rig.data, rig.input.cycle);
  rig.input.force = Vector3(0, 0, 5.5);
  CHECK(rig.step().state == SafetyState::kRetreat);
  CHECK(rig.data.log.newest().cycle == rig.input.cycle - 1);
  CHECK(rig.data.log.size() == 8);  // 3, operator stop, reset, and the 3 of the new latch
}
