#include "board/board_sections.hpp"

namespace ius::board {

// The Gaz et al. sigmoid model's vectors; the caller checks the section's keys.
void parseFriction(const YamlField& field, GazFriction& friction) {
  const YamlField phi1 = field.at("phi1");
  friction.phi1 = phi1.vector<kArmDof>();
  if ((friction.phi1.array() < 0.0).any()) phi1.fail("7 friction amplitudes >= 0 (Nm)");
  const YamlField phi2 = field.at("phi2");
  friction.phi2 = phi2.vector<kArmDof>();
  if ((friction.phi2.array() <= 0.0).any()) phi2.fail("7 sigmoid slopes > 0 (s/rad)");
  friction.phi3 = field.at("phi3").vector<kArmDof>();
}

void parseControl(const YamlField& field, Control& control) {
  field.allowKeys({"rate_hz", "rt_cpu", "rt_priority"});
  control.rate_hz = field.at("rate_hz").numberIn(100.0, 8000.0);
  control.rt_cpu = static_cast<int>(field.at("rt_cpu").integerIn(0, 1023));
  control.rt_priority = static_cast<int>(field.at("rt_priority").integerIn(1, 99));
}

void parseGains(const YamlField& field, Gains& gains) {
  field.allowKeys(
      {"surface", "joint", "nullspace", "gravity_comp_damping", "friction_compensation"});

  const YamlField surface = field.at("surface");
  surface.allowKeys({"stiffness", "damping_ratio", "orientation_jacobian"});
  const YamlField surface_stiffness = surface.at("stiffness");
  gains.surface.stiffness = surface_stiffness.vector<6>();
  if ((gains.surface.stiffness.array() < 0.0).any()) {
    surface_stiffness.fail("6 stiffnesses >= 0 (s1, s2, d in N/m; eps in Nm/rad)");
  }
  gains.surface.damping_ratio = surface.at("damping_ratio").numberIn(0.1, 2.0);
  if (const auto coupling = surface.find("orientation_jacobian")) {
    gains.surface.orientation_jacobian = coupling->oneOf({"decoupled", "exact"}) == "exact"
                                             ? OrientationJacobian::kExact
                                             : OrientationJacobian::kDecoupled;
  }

  const YamlField joint = field.at("joint");
  joint.allowKeys({"stiffness", "damping_ratio"});
  const YamlField joint_stiffness = joint.at("stiffness");
  gains.joint.stiffness = joint_stiffness.vector<kArmDof>();
  if ((gains.joint.stiffness.array() < 0.0).any()) joint_stiffness.fail("7 stiffnesses >= 0");
  gains.joint.damping_ratio = joint.at("damping_ratio").numberIn(0.1, 2.0);

  const YamlField nullspace = field.at("nullspace");
  nullspace.allowKeys({"stiffness", "damping", "posture"});
  gains.nullspace.stiffness = nullspace.at("stiffness").nonNegative();
  gains.nullspace.damping = nullspace.at("damping").nonNegative();
  gains.nullspace.posture = nullspace.at("posture").vector<kArmDof>();

  const YamlField damping = field.at("gravity_comp_damping");
  gains.gravity_comp_damping = damping.vector<kArmDof>();
  if ((gains.gravity_comp_damping.array() < 0.0).any()) damping.fail("7 dampings >= 0");

  if (const auto compensation = field.find("friction_compensation")) {
    compensation->allowKeys({"fraction", "phi1", "phi2", "phi3"});
    gains.friction_compensation.fraction = compensation->at("fraction").numberIn(0.0, 1.0);
    parseFriction(*compensation, gains.friction_compensation.model);
  }
}

}  // namespace ius::board
