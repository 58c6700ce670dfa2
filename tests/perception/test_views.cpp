#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"
#include "perception/core/pose.hpp"
#include "perception/views/view_planner.hpp"

using namespace ius;
using namespace ius::perception;

namespace {

model::JointVector readyPose() {
  model::JointVector q;
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

Obstacles cell() {
  Obstacles o;
  o.phantom_box =
      Eigen::AlignedBox3d(Eigen::Vector3d(0.42, -0.065, 0.0), Eigen::Vector3d(0.58, 0.065, 0.06));
  return o;
}

}  // namespace

TEST_CASE("Orbit pose: z-axis through the centre at the tilt and distance") {
  const Eigen::Vector3d c(0.5, 0.0, 0.0), n = Eigen::Vector3d(0.1, 0, 1).normalized();
  for (int i = 0; i < 8; ++i) {
    const Eigen::Isometry3d p = orbitCameraPose(c, n, M_PI / 4, 0.30, i * 0.7);
    const Eigen::Vector3d z = p.linear().col(2);
    REQUIRE((p.translation() + 0.30 * z - c).norm() < 1e-12);
    REQUIRE(std::acos(-z.dot(n)) == Approx(M_PI / 4).margin(1e-12));
    REQUIRE((p.linear().transpose() * p.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    REQUIRE(p.linear().determinant() == Approx(1.0));
  }
}

TEST_CASE("Orbit plan on the sim Panda: views reached by IK, limits held, moves clear") {
  const board::Board b = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  const model::Model m = model::buildModel(b);
  const Eigen::Vector3d centre(0.5, 0.0, 0.0);
  ViewPlanOptions o;
  o.views = 8;
  const ViewPlan plan =
      planOrbit(m, "camera", centre, Eigen::Vector3d::UnitZ(), cell(), readyPose(), o);
  INFO(plan.skipped.size() << " skipped: " << (plan.skipped.empty() ? "" : plan.skipped.front()));
  int reachable = 0;
  model::Data d;
  const model::FrameIndex cam = model::frameIndex(m, "camera");
  for (const auto& v : plan.views) {
    if (!v.reachable) continue;
    ++reachable;
    for (int j = 0; j < model::kDof; ++j) {
      REQUIRE(v.q[j] >= m.limits.position_min[j]);
      REQUIRE(v.q[j] <= m.limits.position_max[j]);
    }
    model::forwardKinematics(m, d, v.q);
    const Eigen::Isometry3d p = toIsometry(model::framePose(m, d, cam));
    REQUIRE((p.translation() - v.base_T_camera.translation()).norm() < 2e-4);
    REQUIRE((p.translation() + 0.30 * p.linear().col(2) - centre).norm() < 1e-3);
  }
  REQUIRE(reachable >= 6);
  REQUIRE(plan.waypoints.size() == size_t(reachable) + 1);
  for (size_t i = 1; i < plan.waypoints.size(); ++i) {
    REQUIRE(
        segmentClear(m, d, plan.waypoints[i - 1], plan.waypoints[i], cell(), o.clearance_m, 40));
  }
}

TEST_CASE("Orbit plan: unreachable views are skipped and reported") {
  const board::Board b = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  const model::Model m = model::buildModel(b);
  ViewPlanOptions o;
  o.views = 4;
  o.distance_m = 1.5;  // beyond the Panda's reach from this centre
  o.ik.max_iterations = 100;
  const ViewPlan plan = planOrbit(m, "camera", Eigen::Vector3d(0.5, 0, 0), Eigen::Vector3d::UnitZ(),
                                  cell(), readyPose(), o);
  REQUIRE(plan.skipped.size() == 4);
  REQUIRE_THAT(plan.skipped.front(), Catch::Contains("IK did not converge"));
  REQUIRE(plan.waypoints.size() == 1);
  REQUIRE_THROWS_WITH(planOrbit(m, "nope", Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(),
                                cell(), readyPose(), o),
                      Catch::Contains("nope"));
}

TEST_CASE("Segment check finds a move through the table") {
  const board::Board b = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  const model::Model m = model::buildModel(b);
  model::Data d;
  model::JointVector down = readyPose();
  down[1] = 1.7;  // shoulder forward and down: the hand goes below the table top
  down[3] = -0.1;
  std::string why;
  REQUIRE_FALSE(segmentClear(m, d, readyPose(), down, cell(), 0.02, 20, &why));
  REQUIRE_THAT(why, Catch::Contains("table"));
}
