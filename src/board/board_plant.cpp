// The `plant:` section: what the simulator adds to the URDF (friction, sensor noise, tissue).
// Only simulated boards have it; every field is optional and falls back to PlantConfig's default.
#include <cmath>

#include "board/board_sections.hpp"

namespace ius::board {

namespace {

void parseNoise(const YamlField& field, SensorNoise& noise) {
  field.allowKeys({"joint_position_rad", "joint_velocity_rad_s", "force_n", "torque_nm"});
  if (auto f = field.find("joint_position_rad")) noise.joint_position_rad = f->nonNegative();
  if (auto f = field.find("joint_velocity_rad_s")) noise.joint_velocity_rad_s = f->nonNegative();
  if (auto f = field.find("force_n")) noise.force_n = f->nonNegative();
  if (auto f = field.find("torque_nm")) noise.torque_nm = f->nonNegative();
}

void parseTissue(const YamlField& field, TissueContact& tissue) {
  field.allowKeys({"winkler_modulus_n_per_m3", "damping_n_s_per_m3", "friction_coefficient",
                   "friction_slip_speed_m_s", "face_length_m", "face_width_m", "samples_length",
                   "samples_width"});
  if (auto f = field.find("winkler_modulus_n_per_m3"))
    tissue.winkler_modulus_n_per_m3 = f->positive();
  if (auto f = field.find("damping_n_s_per_m3")) tissue.damping_n_s_per_m3 = f->nonNegative();
  if (auto f = field.find("friction_coefficient"))
    tissue.friction_coefficient = f->numberIn(0.0, 2.0);
  if (auto f = field.find("friction_slip_speed_m_s"))
    tissue.friction_slip_speed_m_s = f->positive();
  if (auto f = field.find("face_length_m")) tissue.face_length_m = f->numberIn(1e-3, 0.2);
  if (auto f = field.find("face_width_m")) tissue.face_width_m = f->numberIn(1e-3, 0.2);
  if (auto f = field.find("samples_length"))
    tissue.samples_length = static_cast<int>(f->integerIn(1, 64));
  if (auto f = field.find("samples_width"))
    tissue.samples_width = static_cast<int>(f->integerIn(1, 64));
}

}  // namespace

void parsePlant(const YamlField& field, PlantConfig& plant) {
  field.allowKeys({"timestep_s", "seed", "friction", "noise", "tissue"});
  if (auto f = field.find("timestep_s")) plant.timestep_s = f->numberIn(1.0e-5, 1.0e-2);
  if (auto f = field.find("seed"))
    plant.seed = static_cast<std::uint64_t>(f->integerIn(0, 1L << 62));
  if (auto f = field.find("friction")) {
    f->allowKeys({"phi1", "phi2", "phi3"});
    parseFriction(*f, plant.friction);
  }
  if (auto f = field.find("noise")) parseNoise(*f, plant.noise);
  if (auto f = field.find("tissue")) parseTissue(*f, plant.tissue);
}

}  // namespace ius::board
