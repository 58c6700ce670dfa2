// Building the model from URDF and board: structure, payloads and the errors for bad input.
#include <fstream>

#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"

namespace {

using namespace ius;
using Catch::Matchers::Contains;

model::ChainSpec simSpec() {
  return model::chainSpecFromBoard(board::loadBoard(IUS_BOARDS_DIR "/sim"));
}

}  // namespace

TEST_CASE("the sim board builds a 7-DoF model with its tool frames and payloads", "[model]") {
  const board::Board board = board::loadBoard(IUS_BOARDS_DIR "/sim");
  const model::Model model = model::buildModel(board);
  for (const char* name : {"panda_link0", "panda_link7", "panda_link8", "flange", "probe_tcp",
                           "camera", "ft_sensor"}) {
    INFO(name);
    CHECK(model::frameIndex(model, name) >= 0);
  }
  CHECK(model::frameIndex(model, "no_such_frame") == -1);

  // Link masses of Gaz et al. plus every payload end up in the moving bodies.
  double total = 0.0;
  for (const auto& joint : model.joints) total += joint.inertia.mass;
  double payload = 0.0;
  for (const auto& p : board.robot.payloads) payload += p.mass_kg;
  const double links = 4.970684 + 0.646926 + 3.228604 + 3.587895 + 1.225946 + 1.666555 + 0.735522;
  CHECK(total == Approx(links + payload).epsilon(1e-12));
  CHECK(model.limits.effort_max[0] == 87.0);
  CHECK(model.limits.effort_max[6] == 12.0);

  // At q = 0 the flange of the Panda sits at x = 0.088, z = 0.333 + 0.316 + 0.384 - 0.107.
  model::Data data;
  model::forwardKinematics(model, data, model::JointVector::Zero());
  const model::Transform flange = model::framePose(model, data, model::frameIndex(model, "flange"));
  CHECK(flange.translation.x() == Approx(0.088).margin(1e-12));
  CHECK(flange.translation.y() == Approx(0.0).margin(1e-12));
  CHECK(flange.translation.z() == Approx(0.333 + 0.316 + 0.384 - 0.107).margin(1e-12));
}

TEST_CASE("a chain with the wrong joint count is rejected", "[model][bad-input]") {
  model::ChainSpec spec = simSpec();
  spec.tip_link = "panda_link5";
  CHECK_THROWS_WITH(model::buildModel(spec), Contains("5 moving joints") && Contains("expected 7"));
}

TEST_CASE("unknown links and unreadable URDFs are rejected with the name", "[model][bad-input]") {
  model::ChainSpec spec = simSpec();
  spec.base_link = "table";
  CHECK_THROWS_WITH(model::buildModel(spec), Contains("'table'") && Contains("base_link"));
  spec = simSpec();
  spec.tip_link = "gripper";
  CHECK_THROWS_WITH(model::buildModel(spec), Contains("'gripper'"));
  spec = simSpec();
  spec.urdf_path = "/nonexistent/robot.urdf";
  CHECK_THROWS_WITH(model::buildModel(spec), Contains("/nonexistent/robot.urdf"));
}

TEST_CASE("a prismatic joint in the chain is rejected", "[model][bad-input]") {
  model::ChainSpec spec = simSpec();
  std::ifstream in(spec.urdf_path);
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto at = urdf.find("name=\"panda_joint3\" type=\"revolute\"");
  REQUIRE(at != std::string::npos);
  urdf.replace(urdf.find("revolute", at), 8, "prismatic");
  const std::string path = "/tmp/ius_test_prismatic.urdf";
  std::ofstream(path) << urdf;
  spec.urdf_path = path;
  CHECK_THROWS_WITH(model::buildModel(spec), Contains("panda_joint3"));
}

TEST_CASE("signed-permutation joint origins take the column path and give the same kinematics",
          "[model]") {
  const board::Board board = board::loadBoard(IUS_BOARDS_DIR "/sim");
  const model::Model fast = model::buildModel(board);
  int permutations = 0;
  for (const model::Joint& joint : fast.joints) permutations += joint.origin_is_signed_permutation;
  CHECK(permutations == model::kDof);  // the Panda's rpy are all multiples of pi/2

  // The same model forced through the general product.
  model::Model general = fast;
  for (model::Joint& joint : general.joints) joint.origin_is_signed_permutation = false;
  model::Data a, b;
  const model::JointVector q =
      (model::JointVector() << 0.3, -0.7, 0.2, -2.1, 0.4, 1.9, -0.6).finished();
  model::forwardKinematics(fast, a, q);
  model::forwardKinematics(general, b, q);
  for (int i = 0; i < model::kDof; ++i) {
    CHECK((a.joint_pose[static_cast<std::size_t>(i)].rotation -
           b.joint_pose[static_cast<std::size_t>(i)].rotation)
              .cwiseAbs()
              .maxCoeff() == 0.0);
    CHECK((a.joint_pose[static_cast<std::size_t>(i)].translation -
           b.joint_pose[static_cast<std::size_t>(i)].translation)
              .norm() == 0.0);
  }

  // A general rotation is left to the product, and untouched.
  model::Joint tilted;
  tilted.origin.rotation = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Matrix3d before = tilted.origin.rotation;
  model::classifyOrigin(tilted);
  CHECK_FALSE(tilted.origin_is_signed_permutation);
  CHECK(tilted.origin.rotation == before);
  // A rotation by -pi/2 about x with cos(pi/2)'s rounding is snapped to its exact permutation.
  model::Joint quarter;
  quarter.origin.rotation =
      Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  model::classifyOrigin(quarter);
  REQUIRE(quarter.origin_is_signed_permutation);
  CHECK(quarter.column_source == std::array<int, 3>{0, 2, 1});
  CHECK(quarter.column_sign == std::array<double, 3>{1.0, -1.0, 1.0});
}
