#include "perception/views/view_planner.hpp"

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "perception/core/pose.hpp"

namespace ius::perception {

IkResult solveIk(const model::Model& model, model::Data& data, model::FrameIndex frame,
                 const Eigen::Isometry3d& target, const model::JointVector& q_seed,
                 const IkOptions& o) {
  const model::JointVector lo = model.limits.position_min.array() + o.limit_margin_rad;
  const model::JointVector hi = model.limits.position_max.array() - o.limit_margin_rad;
  const model::JointVector mid = 0.5 * (model.limits.position_min + model.limits.position_max);
  IkResult r;
  r.q = q_seed.cwiseMax(lo).cwiseMin(hi);
  model::Jacobian J;
  for (r.iterations = 0; r.iterations < o.max_iterations; ++r.iterations) {
    model::forwardKinematics(model, data, r.q);
    const Eigen::Isometry3d pose = toIsometry(model::framePose(model, data, frame));
    Eigen::Matrix<double, 6, 1> err;
    err.head<3>() = target.translation() - pose.translation();
    const Eigen::AngleAxisd aa(target.linear() * pose.linear().transpose());
    err.tail<3>() = aa.angle() * aa.axis();
    r.position_error_m = err.head<3>().norm();
    r.rotation_error_rad = std::abs(aa.angle());
    if (r.position_error_m < o.position_tolerance_m &&
        r.rotation_error_rad < o.rotation_tolerance_rad) {
      r.converged = true;
      break;
    }
    model::frameJacobian(model, data, frame, J);
    // Damping and the posture pull fade out near the goal: the damped inverse is not an exact
    // null-space projector, so both would otherwise leave a residual task error.
    const double fade = std::min(1.0, (r.position_error_m + 0.1 * r.rotation_error_rad) / 0.01);
    const double lambda = o.damping * fade + 1e-4;
    const Eigen::Matrix<double, 6, 6> JJt =
        J * J.transpose() + lambda * lambda * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 7, 6> Jpinv =
        J.transpose() * JJt.ldlt().solve(Eigen::Matrix<double, 6, 6>::Identity());
    // Limit the step so the linearisation holds.
    Eigen::Matrix<double, 6, 1> step = err;
    if (step.head<3>().norm() > 0.05) step.head<3>() *= 0.05 / step.head<3>().norm();
    if (step.tail<3>().norm() > 0.3) step.tail<3>() *= 0.3 / step.tail<3>().norm();
    const model::JointMatrix N = model::JointMatrix::Identity() - Jpinv * J;
    const model::JointVector dq = Jpinv * step + N * (o.nullspace_gain * fade * (mid - r.q));
    r.q = (r.q + dq).cwiseMax(lo).cwiseMin(hi);
  }
  return r;
}

Eigen::Isometry3d orbitCameraPose(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                                  double tilt_rad, double distance_m, double azimuth_rad) {
  const Eigen::Vector3d n = normal.normalized();
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  const Eigen::Vector3d radial = std::cos(azimuth_rad) * e1 + std::sin(azimuth_rad) * e2;
  const Eigen::Vector3d eye =
      centre + distance_m * (std::cos(tilt_rad) * n + std::sin(tilt_rad) * radial);
  const Eigen::Vector3d z = (centre - eye).normalized();
  const Eigen::Vector3d x = n.cross(radial).normalized();  // orbit tangent, perpendicular to z
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() << x, z.cross(x), z;
  pose.translation() = eye;
  return pose;
}

bool segmentClear(const model::Model& model, model::Data& data, const model::JointVector& a,
                  const model::JointVector& b, const Obstacles& obstacles, double clearance_m,
                  int samples, std::string* why) {
  const Eigen::AlignedBox3d box(obstacles.phantom_box.min().array() - clearance_m,
                                obstacles.phantom_box.max().array() + clearance_m);
  const Eigen::Vector3d n = obstacles.table_normal.normalized();
  for (int s = 0; s <= samples; ++s) {
    const model::JointVector q = a + (b - a) * (double(s) / samples);
    model::forwardKinematics(model, data, q);
    // Joints from the elbow on, and every tool frame (camera, probe, flange).
    std::vector<std::pair<std::string, Eigen::Vector3d>> points;
    for (int j = 2; j < model::kDof; ++j)
      points.emplace_back("joint " + std::to_string(j + 1), data.joint_pose[j].translation);
    for (int f = 0; f < model.frame_count; ++f) {
      if (model.frames[f].joint < 2) continue;  // the base and shoulder stay on the mount
      points.emplace_back(
          model.frames[f].name.data(),
          model::framePose(model, data, static_cast<model::FrameIndex>(f)).translation);
    }
    for (const auto& [name, p] : points) {
      const double h = n.dot(p - obstacles.table_point);
      const char* hit = h < clearance_m   ? "the table"
                        : box.contains(p) ? "the phantom box"
                                          : nullptr;
      if (hit) {
        if (why) {
          std::ostringstream m;
          m << name << " reaches " << hit << " at sample " << s << "/" << samples;
          *why = m.str();
        }
        return false;
      }
    }
  }
  return true;
}

ViewPlan planOrbit(const model::Model& model, const std::string& camera_frame,
                   const Eigen::Vector3d& centre, const Eigen::Vector3d& normal,
                   const Obstacles& obstacles, const model::JointVector& q_start,
                   const ViewPlanOptions& o) {
  const model::FrameIndex frame = model::frameIndex(model, camera_frame);
  if (frame < 0) throw std::invalid_argument("robot has no frame '" + camera_frame + "'");
  if (o.views < 1) throw std::invalid_argument("views must be >= 1");
  model::Data data;
  ViewPlan plan;
  plan.waypoints.push_back(q_start);
  model::JointVector seed = q_start;
  for (int i = 0; i < o.views; ++i) {
    PlannedView view;
    view.azimuth_rad = 2.0 * M_PI * i / o.views;
    view.base_T_camera =
        orbitCameraPose(centre, normal, o.tilt_deg * M_PI / 180.0, o.distance_m, view.azimuth_rad);
    const Eigen::Isometry3d orbit_pose = view.base_T_camera;
    std::vector<model::JointVector> seeds = {seed, q_start};
    seeds.insert(seeds.end(), o.extra_ik_seeds.begin(), o.extra_ik_seeds.end());
    std::vector<double> rolls = o.roll_candidates_deg;
    if (rolls.empty()) rolls.push_back(0.0);
    IkResult best;
    best.position_error_m = std::numeric_limits<double>::infinity();
    std::string blocked;
    for (size_t r = 0; r < rolls.size() && !view.reachable; ++r) {
      const Eigen::Isometry3d target =
          orbit_pose * Eigen::AngleAxisd(rolls[r] * M_PI / 180.0, Eigen::Vector3d::UnitZ());
      for (size_t s = 0; s < seeds.size() && !view.reachable; ++s) {
        const IkResult ik = solveIk(model, data, frame, target, seeds[s], o.ik);
        if (!ik.converged) {
          if (ik.position_error_m < best.position_error_m) best = ik;
          continue;
        }
        std::string why;
        if (!segmentClear(model, data, plan.waypoints.back(), ik.q, obstacles, o.clearance_m,
                          o.samples_per_segment, &why)) {
          if (blocked.empty()) blocked = why;
          continue;
        }
        view.reachable = true;
        view.q = ik.q;
        view.base_T_camera = target;
        plan.waypoints.push_back(ik.q);
        seed = ik.q;
      }
    }
    if (!view.reachable) {
      std::ostringstream m;
      m << "view " << i << " (azimuth " << view.azimuth_rad * 180 / M_PI << " deg): ";
      if (!blocked.empty()) {
        m << "move blocked: " << blocked;
      } else {
        m << "IK did not converge (best: position " << best.position_error_m * 1e3
          << " mm, rotation " << best.rotation_error_rad * 180 / M_PI << " deg)";
      }
      view.reason = m.str();
    }
    if (!view.reachable) plan.skipped.push_back(view.reason);
    plan.views.push_back(view);
  }
  return plan;
}

}  // namespace ius::perception
