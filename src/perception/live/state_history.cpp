#include "perception/live/state_history.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace ius::perception {

StateHistory::StateHistory(std::size_t capacity, double max_gap_s)
    : capacity_(capacity), max_gap_s_(max_gap_s) {
  if (capacity < 2) {
    throw std::invalid_argument("state history: capacity = " + std::to_string(capacity) +
                                " must be >= 2");
  }
  if (!(max_gap_s > 0.0)) {
    throw std::invalid_argument("state history: max_gap_s = " + std::to_string(max_gap_s) +
                                " must be > 0");
  }
}

bool StateHistory::push(const StateSample& sample) {
  if (!samples_.empty() && !(sample.t_s > samples_.back().t_s)) return false;
  samples_.push_back(sample);
  while (samples_.size() > capacity_) samples_.pop_front();
  return true;
}

std::optional<model::JointVector> StateHistory::jointsAt(double t_s) const {
  if (samples_.empty() || t_s < samples_.front().t_s || t_s > samples_.back().t_s) {
    return std::nullopt;
  }
  // The first sample at or after t.
  const auto after = std::lower_bound(samples_.begin(), samples_.end(), t_s,
                                      [](const StateSample& s, double t) { return s.t_s < t; });
  if (after->t_s == t_s) return after->q;
  const auto before = std::prev(after);
  const double gap = after->t_s - before->t_s;
  if (gap > max_gap_s_) return std::nullopt;
  const double u = (t_s - before->t_s) / gap;
  return ((1.0 - u) * before->q + u * after->q).eval();
}

std::optional<StateSample> StateHistory::newest() const {
  if (samples_.empty()) return std::nullopt;
  return samples_.back();
}

}  // namespace ius::perception
