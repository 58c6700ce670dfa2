#include "control/controller/task_impedance.hpp"

#include <algorithm>
#include <cmath>

namespace ius::controller {

bool TaskImpedance::finishByPerturbation(const Matrix6& v) {
  // u'_q = u_q + sum_p u_p a_pq / (a_qq - a_pp): needs every gap far wider than its coupling.
  Matrix6 correction = Matrix6::Identity();
  for (int p = 0; p < kTaskDim; ++p) {
    for (int q = p + 1; q < kTaskDim; ++q) {
      const double coupling = rotated_(p, q);
      const double gap = rotated_(q, q) - rotated_(p, p);
      if (!(std::abs(coupling) <= 1e-6 * std::abs(gap))) return false;
      correction(p, q) = coupling / gap;
      correction(q, p) = -correction(p, q);
    }
  }
  vectors_.noalias() = v * correction;
  values_ = rotated_.diagonal();
  return true;
}

void TaskImpedance::sweepInParallelOrder(Matrix6& v) {
  // The 15 pairs of a cyclic sweep in five rounds of three disjoint pairs (a round-robin
  // tournament). Rotations of disjoint pairs commute and do not touch each other's entries, so the
  // three angles of a round come from the same matrix and their divide and square-root chains run
  // side by side instead of one after another.
  static constexpr int kRounds = 5;
  static constexpr double kSeriesCoupling = 1e-3;  // |a_pq / gap| below which the series is exact
  static constexpr int kPairsPerRound = kTaskDim / 2;
  static constexpr int kPairs[kRounds][kPairsPerRound][2] = {{{0, 1}, {2, 3}, {4, 5}},
                                                             {{0, 2}, {1, 4}, {3, 5}},
                                                             {{0, 3}, {1, 5}, {2, 4}},
                                                             {{0, 4}, {1, 3}, {2, 5}},
                                                             {{0, 5}, {1, 2}, {3, 4}}};
  for (const auto& round : kPairs) {
    double cosines[kPairsPerRound];
    double sines[kPairsPerRound];
    for (int r = 0; r < kPairsPerRound; ++r) {
      const int p = round[r][0], q = round[r][1];
      const double apq = rotated_(p, q);
      if (std::abs(apq) <= 1e-300) {
        cosines[r] = 1.0;
        sines[r] = 0.0;
        continue;
      }
      // The rotation in the (p, q) plane that zeroes a_pq (Numerical Recipes' convention):
      // t = tan(angle) = sgn(theta) / (|theta| + sqrt(theta^2 + 1)), theta = gap / (2 a_pq).
      const double gap = rotated_(q, q) - rotated_(p, p);
      const double x = apq / gap;
      if (std::abs(x) <= kSeriesCoupling) {
        // A weak coupling (the warm-started case): t = x (1 - x^2 + 2 x^4) and
        // c = 1 - t^2 / 2 + 3 t^4 / 8, both exact to O(x^6) ~ 1e-18, without square roots.
        const double x2 = x * x;
        const double t = x * (1.0 - x2 + 2.0 * x2 * x2);
        const double t2 = t * t;
        cosines[r] = 1.0 - 0.5 * t2 + 0.375 * t2 * t2;
        sines[r] = t * cosines[r];
        continue;
      }
      const double theta = gap / (2.0 * apq);
      const double t =
          (theta >= 0.0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
      cosines[r] = 1.0 / std::sqrt(t * t + 1.0);
      sines[r] = t * cosines[r];
    }
    // A <- G^T A G as column rotations of A G, a transpose ((A G)^T = G^T A, A symmetric) and
    // the same column rotations again: columns are contiguous, rows are not.
    auto rotateColumns = [&](Matrix6& m) {
      for (int r = 0; r < kPairsPerRound; ++r) {
        const int p = round[r][0], q = round[r][1];
        const Vector6 column_p = m.col(p);
        m.col(p) = cosines[r] * column_p - sines[r] * m.col(q);
        m.col(q) = sines[r] * column_p + cosines[r] * m.col(q);
      }
    };
    rotateColumns(rotated_);
    rotated_.transposeInPlace();
    rotateColumns(rotated_);
    rotateColumns(v);
  }
}

bool TaskImpedance::jacobiFromWarmStart(const Matrix6& b) {
  rotated_.noalias() = vectors_.transpose() * b * vectors_;
  const double scale = rotated_.norm();
  if (!(scale > 0.0) || !std::isfinite(scale)) return false;
  const double tolerance = 1e-15 * scale;
  Matrix6 v = vectors_;
  for (int sweep = 0; sweep <= kMaxSweeps; ++sweep) {
    double off = 0.0;
    for (int p = 0; p < kTaskDim; ++p) {
      for (int q = p + 1; q < kTaskDim; ++q) off += rotated_(p, q) * rotated_(p, q);
    }
    if (std::sqrt(off) <= tolerance) {
      vectors_ = v;
      values_ = rotated_.diagonal();
      last_sweeps_ = sweep;
      return true;
    }
    // Nearly diagonal and well separated: first-order perturbation finishes the job (its error
    // is (off / gap)^2, far below the rounding of the products) for the price of 15 divisions
    // instead of another sweep of square roots.
    if (std::sqrt(off) <= 1e-6 * scale && finishByPerturbation(v)) {
      last_sweeps_ = sweep;
      return true;
    }
    if (sweep == kMaxSweeps) break;
    sweepInParallelOrder(v);
  }
  return false;
}

int TaskImpedance::update(const Matrix6& mobility, const Vector6& stiffness, double damping_ratio,
                          double mobility_floor) {
  const Vector6 k_sqrt = stiffness.cwiseSqrt();
  b_ = k_sqrt.asDiagonal() * mobility * k_sqrt.asDiagonal();

  last_cold_ = !(warm_ && jacobiFromWarmStart(b_));
  if (last_cold_) {
    solver_.compute(b_, Eigen::ComputeEigenvectors);
    vectors_ = solver_.eigenvectors();
    values_ = solver_.eigenvalues();
    last_sweeps_ = 0;
  }
  warm_ = values_.allFinite() && vectors_.allFinite();

  const double floor = mobility_floor * stiffness.minCoeff();
  int floored = 0;
  for (int i = 0; i < kTaskDim; ++i) {
    const double value = values_(i);
    if (!(value >= floor)) ++floored;  // also catches NaN
    const double w2 = value >= floor ? value : floor;
    inverse_square_(i) = 1.0 / w2;
    damping_modal_(i) = 2.0 * damping_ratio / std::sqrt(w2);
  }
  scaled_.noalias() = k_sqrt.asDiagonal() * vectors_;  // S = K^1/2 U
  return floored;
}

Vector6 TaskImpedance::applyInertia(const Vector6& x) const {
  const Vector6 modal = inverse_square_.cwiseProduct(scaled_.transpose() * x);
  return scaled_ * modal;
}

Vector6 TaskImpedance::applyDamping(const Vector6& x) const {
  const Vector6 modal = damping_modal_.cwiseProduct(scaled_.transpose() * x);
  return scaled_ * modal;
}

void TaskImpedance::matrices(Matrix6& inertia, Matrix6& damping) const {
  inertia.noalias() = scaled_ * inverse_square_.asDiagonal() * scaled_.transpose();
  damping.noalias() = scaled_ * damping_modal_.asDiagonal() * scaled_.transpose();
}

int TaskImpedance::compute(const Matrix6& mobility, const Vector6& stiffness, double damping_ratio,
                           double mobility_floor, Matrix6& inertia, Matrix6& damping) {
  const int floored = update(mobility, stiffness, damping_ratio, mobility_floor);
  matrices(inertia, damping);
  return floored;
}

}  // namespace ius::controller
