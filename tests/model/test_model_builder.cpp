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
