#include "sim/plant/winkler_contact.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace ius::sim {

namespace {

void require(bool ok, const char* field, double value, const char* expected) {
  if (!ok) {
    throw std::invalid_argument(std::string("plant.tissue.") + field + " = " +
                                std::to_string(value) + ": expected " + expected);
  }
}

}  // namespace

WinklerContact::WinklerContact(const board::TissueContact& config) : config_(config) {
  require(config.winkler_modulus_n_per_m3 > 0.0, "winkler_modulus_n_per_m3",
          config.winkler_modulus_n_per_m3, "> 0");
  require(config.damping_n_s_per_m3 >= 0.0, "damping_n_s_per_m3", config.damping_n_s_per_m3,
          ">= 0");
  require(config.friction_coefficient >= 0.0, "friction_coefficient", config.friction_coefficient,
          ">= 0");
  require(config.friction_slip_speed_m_s > 0.0, "friction_slip_speed_m_s",
          config.friction_slip_speed_m_s, "> 0");
  require(config.face_length_m > 0.0, "face_length_m", config.face_length_m, "> 0");
  require(config.face_width_m > 0.0, "face_width_m", config.face_width_m, "> 0");
  require(config.samples_length >= 1, "samples_length", config.samples_length, ">= 1");
  require(config.samples_width >= 1, "samples_width", config.samples_width, ">= 1");

  const int nx = config.samples_length;
  const int ny = config.samples_width;
  const double dx = config.face_length_m / nx;
  const double dy = config.face_width_m / ny;
  sample_area_ = dx * dy;
  samples_.reserve(static_cast<std::size_t>(nx * ny));
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      samples_.emplace_back(-0.5 * config.face_length_m + (i + 0.5) * dx,
                            -0.5 * config.face_width_m + (j + 0.5) * dy, 0.0);
    }
  }
}

double WinklerContact::fullFaceStiffness() const {
  return config_.winkler_modulus_n_per_m3 * config_.face_length_m * config_.face_width_m;
}

ContactWrench WinklerContact::compute(TissueSurface& surface, const Eigen::Matrix3d& face_rotation,
                                      const Eigen::Vector3d& face_origin,
                                      const Eigen::Vector3d& linear_velocity,
                                      const Eigen::Vector3d& angular_velocity) const {
  ContactWrench out;
  const double k = config_.winkler_modulus_n_per_m3 * sample_area_;
  const double c = config_.damping_n_s_per_m3 * sample_area_;
  const double vs2 = config_.friction_slip_speed_m_s * config_.friction_slip_speed_m_s;
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const Eigen::Vector3d arm = face_rotation * samples_[i];
    const Eigen::Vector3d p = face_origin + arm;
    double distance = 0.0;
    Eigen::Vector3d normal;
    if (!surface.sampleSignedDistance(static_cast<int>(i), p, distance, normal) || distance >= 0.0)
      continue;
    const double depth = -distance;
    const Eigen::Vector3d v = linear_velocity + angular_velocity.cross(arm);
    const double v_n = normal.dot(v);
    const double depth_rate = -v_n;
    const double f_n = k * depth + c * depth_rate;
    if (f_n <= 0.0) continue;  // tissue does not pull the probe back
    const Eigen::Vector3d v_t = v - v_n * normal;
    const Eigen::Vector3d f =
        f_n * normal -
        (config_.friction_coefficient * f_n / std::sqrt(v_t.squaredNorm() + vs2)) * v_t;
    out.force += f;
    out.moment += arm.cross(f);
    ++out.samples_in_contact;
    if (depth > out.max_depth_m) out.max_depth_m = depth;
  }
  return out;
}

}  // namespace ius::sim
