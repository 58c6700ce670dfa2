// ius-demo: the most complete closed loop the project has, on a board (default boards/sim).
// Today: a joint-space impedance controller with gravity compensation from the model, closing
// the loop over a forward-dynamics integration of the same model at the board's control rate.
// It starts away from the board's posture and shows the arm converging to it and holding.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"

int main(int argc, char** argv) {
  std::string board_dir = "boards/sim";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--board") == 0 && i + 1 < argc) board_dir = argv[++i];
  }
  try {
    using namespace ius;
    const board::Board board = board::loadBoard(board_dir);
    const model::Model model = model::buildModel(board);
    model::Data data;
    const double dt = 1.0 / board.control.rate_hz;
    const model::JointVector target = board.gains.nullspace.posture;
    const model::JointVector stiffness = board.gains.joint.stiffness;

    model::JointVector q = target + model::JointVector::Constant(0.15);
    model::JointVector qdot = model::JointVector::Zero();
    std::printf("ius-demo: board '%s', %.0f Hz, joint impedance + gravity compensation\n",
                board.name.c_str(), board.control.rate_hz);
    std::printf("%8s %14s %14s %12s\n", "t [s]", "|q - q_d| [rad]", "|qdot| [rad/s]", "max|tau| [Nm]");
    const int steps = static_cast<int>(3.0 * board.control.rate_hz);
    double max_torque = 0.0;
    for (int k = 0; k <= steps; ++k) {
      // Controller: tau = K (q_d - q) - D qdot + g(q), D from the damping ratio and M's diagonal.
      model::forwardKinematics(model, data, q);
      model::computeMassMatrix(model, data);
      const model::JointVector gravity = model::computeGravity(model, data);
      model::JointVector damping;
      for (int i = 0; i < model::kDof; ++i) {
        damping[i] = 2.0 * board.gains.joint.damping_ratio * std::sqrt(stiffness[i] * data.mass(i, i));
      }
      model::JointVector tau = stiffness.cwiseProduct(target - q) - damping.cwiseProduct(qdot) + gravity;
      tau = tau.cwiseMax(-board.limits.joints.torque_max).cwiseMin(board.limits.joints.torque_max);
      max_torque = std::max(max_torque, tau.cwiseAbs().maxCoeff());

      // Plant: M qddot = tau - C qdot - g, semi-implicit Euler.
      const model::JointVector bias = model::computeCoriolis(model, data, qdot) + gravity;
      model::factorizeMassMatrix(data);
      const model::JointVector qddot = data.mass_factor.solve(tau - bias);
      qdot += dt * qddot;
      q += dt * qdot;
      if (k % static_cast<int>(0.25 * board.control.rate_hz) == 0) {
        std::printf("%8.2f %14.6f %14.6f %12.3f\n", k * dt, (q - target).norm(), qdot.norm(),
                    tau.cwiseAbs().maxCoeff());
      }
    }
    const double final_error = (q - target).norm();
    std::printf("result: final joint error %.2e rad, peak torque %.1f Nm -> %s\n", final_error,
                max_torque, final_error < 1e-3 ? "converged" : "NOT converged");
    return final_error < 1e-3 ? 0 : 1;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "ius-demo: %s\n", error.what());
    return 1;
  }
}
