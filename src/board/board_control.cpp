#include "board/board_sections.hpp"

namespace ius::board {

void parseControl(const YamlField& field, Control& control) {
  field.allowKeys({"rate_hz", "rt_cpu", "rt_priority"});
  control.rate_hz = field.at("rate_hz").numberIn(100.0, 8000.0);
  control.rt_cpu = static_cast<int>(field.at("rt_cpu").integerIn(0, 1023));
  control.rt_priority = static_cast<int>(field.at("rt_priority").integerIn(1, 99));
}

void parseGains(const YamlField& field, Gains& gains) {
  field.allowKeys({"surface", "joint", "nullspace", "gravity_comp_damping"});

  const YamlField surface = field.at("surface");
  surface.allowKeys({"stiffness", "damping_ratio"});
  const YamlField surface_stiffness = surface.at("stiffness");
  gains.surface.stiffness = surface_stiffness.vector<6>();
  if ((gains.surface.stiffness.array() < 0.0).any()) {
    surface_stiffness.fail("6 stiffnesses >= 0 (s1, s2, d in N/m; eps in Nm/rad)");
  }
  gains.surface.damping_ratio = surface.at("damping_ratio").numberIn(0.1, 2.0);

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
}

}  // namespace ius::board
