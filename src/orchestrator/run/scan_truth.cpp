#include "orchestrator/run/scan_truth.hpp"

#include <algorithm>
#include <cmath>

namespace ius::orchestrator {

namespace {

// 1 mm apart on the 40 x 12 mm face: the average converges (9 x 3 points, 5 x 6 mm apart,
// alias the dome's 22 mm folds across the face's width by degrees).
constexpr int kFacePointsLength = 41;
constexpr int kFacePointsWidth = 13;

}  // namespace

Eigen::Vector3d faceAveragedNormal(const ultrasound::Phantom& phantom,
                                   const Eigen::Isometry3d& base_T_probe, double face_length_m,
                                   double face_width_m) {
  const Eigen::Isometry3d phantom_T_probe = phantom.baseTPhantom().inverse() * base_T_probe;
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int i = 0; i < kFacePointsLength; ++i) {
    for (int j = 0; j < kFacePointsWidth; ++j) {
      const double x = (i / (kFacePointsLength - 1.0) - 0.5) * face_length_m;
      const double y = (j / (kFacePointsWidth - 1.0) - 0.5) * face_width_m;
      const Eigen::Vector3d p = phantom_T_probe * Eigen::Vector3d(x, y, 0.0);
      const Eigen::Vector3d n = phantom.surfaceNormal(p.x(), p.y());
      if (n.allFinite() && std::isfinite(phantom.surfaceHeight(p.x(), p.y()))) sum += n;
    }
  }
  if (sum.norm() == 0.0) return Eigen::Vector3d::Constant(NAN);
  return phantom.baseTPhantom().linear() * sum.normalized();
}

double meshErrorRms(const geometry::TriangleMesh& mesh, const ultrasound::Phantom& phantom) {
  // Vertices this close to the table are the table's (or the dome's rim, where the height field
  // is vertical and the height difference says nothing about the distance).
  constexpr double kTableBand = 0.002;
  const Eigen::Isometry3d phantom_T_base = phantom.baseTPhantom().inverse();
  double sum = 0.0;
  std::size_t n = 0;
  for (const Eigen::Vector3d& vertex : mesh.vertices) {
    const Eigen::Vector3d p = phantom_T_base * vertex;
    const double height = phantom.surfaceHeight(p.x(), p.y());
    if (!std::isfinite(height) || p.z() < kTableBand || height < kTableBand) continue;
    const Eigen::Vector3d normal = phantom.surfaceNormal(p.x(), p.y());
    const double distance = (p.z() - height) * normal.z();
    sum += distance * distance;
    ++n;
  }
  return n > 0 ? std::sqrt(sum / static_cast<double>(n)) : NAN;
}

ScanTruth measureAgainstPhantom(const TelemetryTable& telemetry, const ultrasound::Phantom& phantom,
                                const board::Board& board, double t_from_s, double t_to_s) {
  const auto& t = telemetry.column("t_s");
  const auto& contact = telemetry.column("in_contact");
  const auto& force = telemetry.column("force_n");
  const auto& d_d = telemetry.column("d_d");
  const auto& x = telemetry.column("tcp_x");
  const auto& y = telemetry.column("tcp_y");
  const auto& z = telemetry.column("tcp_z");
  const auto& qw = telemetry.column("tcp_qw");
  const auto& qx = telemetry.column("tcp_qx");
  const auto& qy = telemetry.column("tcp_qy");
  const auto& qz = telemetry.column("tcp_qz");
  const double face_length = board.plant ? board.plant->tissue.face_length_m : 0.040;
  const double face_width = board.plant ? board.plant->tissue.face_width_m : 0.012;
  const Eigen::Isometry3d phantom_T_base = phantom.baseTPhantom().inverse();

  ScanTruth truth;
  // The impedance's stiffness along d: the rest point in contact is d_d + F_n / K_d.
  const double k_d = board.gains.surface.stiffness[2];
  double d_sq = 0.0, d_setpoint_sq = 0.0, angle_sq = 0.0, force_sum = 0.0;
  std::size_t angle_samples = 0;
  for (std::size_t r = 0; r < telemetry.rows(); ++r) {
    if (std::isfinite(force[r])) truth.max_force_n = std::max(truth.max_force_n, force[r]);
    if (t[r] < t_from_s || t[r] > t_to_s || contact[r] < 0.5) continue;
    Eigen::Isometry3d base_T_probe = Eigen::Isometry3d::Identity();
    base_T_probe.linear() = Eigen::Quaterniond(qw[r], qx[r], qy[r], qz[r]).normalized().matrix();
    base_T_probe.translation() = Eigen::Vector3d(x[r], y[r], z[r]);
    // The tip against the true surface under it: its height above the surface point, along the
    // surface's normal there (exact for a locally flat surface; the dome's curvature radius is
    // centimetres against a sub-millimetre distance).
    const Eigen::Vector3d tip = phantom_T_base * base_T_probe.translation();
    const double height = phantom.surfaceHeight(tip.x(), tip.y());
    const Eigen::Vector3d n = phantom.surfaceNormal(tip.x(), tip.y());
    if (!std::isfinite(height) || !n.allFinite() || !std::isfinite(d_d[r])) continue;
    const double d_true = (tip - Eigen::Vector3d(tip.x(), tip.y(), height)).dot(n);
    const double d_eq = d_d[r] + force[r] / k_d;
    d_sq += (d_true - d_eq) * (d_true - d_eq);
    d_setpoint_sq += (d_true - d_d[r]) * (d_true - d_d[r]);
    force_sum += force[r];
    ++truth.samples;
    const Eigen::Vector3d normal =
        faceAveragedNormal(phantom, base_T_probe, face_length, face_width);
    if (normal.allFinite()) {
      // The probe looks along its tcp z, into the tissue: aligned is tcp z = -normal.
      const Eigen::Vector3d axis = base_T_probe.linear().col(2);
      const double angle = std::atan2(axis.cross(-normal).norm(), axis.dot(-normal));
      angle_sq += angle * angle;
      ++angle_samples;
    }
  }
  if (truth.samples > 0) {
    truth.d_rms_m = std::sqrt(d_sq / static_cast<double>(truth.samples));
    truth.d_setpoint_rms_m = std::sqrt(d_setpoint_sq / static_cast<double>(truth.samples));
    truth.contact_force_n = force_sum / static_cast<double>(truth.samples);
  } else {
    truth.d_rms_m = truth.d_setpoint_rms_m = truth.contact_force_n = NAN;
  }
  truth.normal_error_rms_deg =
      angle_samples > 0 ? std::sqrt(angle_sq / angle_samples) * 180.0 / M_PI : NAN;
  return truth;
}

}  // namespace ius::orchestrator
