#include "ultrasound/confidence/confidence_map.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ius::ultrasound {

namespace {
constexpr double kWeightFloor = 1e-6;  // keeps the graph connected across strong edges

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i] * b[i];
  return sum;
}
}  // namespace

ConfidenceMap::ConfidenceMap(const board::UsConfidence& params, int width, int height)
    : params_(params), width_(width), height_(height) {
  rows_ = height / std::max(1, params.downsample);
  if (width < 2 || rows_ < 4) {
    throw std::invalid_argument("confidence.downsample = " + std::to_string(params.downsample) +
                                ": leaves " + std::to_string(rows_) + " graph rows of a " +
                                std::to_string(width) + " x " + std::to_string(height) +
                                " image (expected at least 4)");
  }
  stride_ = width_ + 2;
  const std::size_t nodes = static_cast<std::size_t>(rows_) * stride_;
  for (std::vector<double>* v : {&g_, &east_, &south_, &south_east_, &south_west_, &degree_, &rhs_,
                                 &x_, &factor_c_, &factor_m_, &r_, &z_, &p_, &q_}) {
    v->assign(nodes, 0.0);
  }
  reset();
}

void ConfidenceMap::reset() {
  // A linear ramp from the source to the sink: the homogeneous medium's answer.
  for (int r = 1; r < rows_ - 1; ++r) {
    for (int u = 0; u < width_; ++u) x_[node(r, u)] = 1.0 - r / (rows_ - 1.0);
  }
  warm_ = false;
}

void ConfidenceMap::apply(const std::vector<double>& in, std::vector<double>& out) const {
  const int s = stride_;
  for (int r = 1; r < rows_ - 1; ++r) {
    const std::size_t row = node(r, 0), up = node(r - 1, 0);
    const double* x = &in[row];
    const double *e = &east_[row], *sth = &south_[row], *se = &south_east_[row],
                 *sw = &south_west_[row];
    const double *e_up = &south_[up], *se_up = &south_east_[up], *sw_up = &south_west_[up];
    const double* d = &degree_[row];
    double* y = &out[row];
    for (int u = 0; u < width_; ++u) {
      y[u] = d[u] * x[u] - e[u] * x[u + 1] - e[u - 1] * x[u - 1] - sth[u] * x[u + s] -
             e_up[u] * x[u - s] - se[u] * x[u + s + 1] - se_up[u - 1] * x[u - s - 1] -
             sw[u] * x[u + s - 1] - sw_up[u + 1] * x[u - s + 1];
    }
  }
}

// M^-1 in: the tridiagonal solve of every column (Thomas), rows outer so the columns vectorise.
void ConfidenceMap::precondition(const std::vector<double>& in, std::vector<double>& out) const {
  const int last = rows_ - 2;
  for (int u = 0; u < width_; ++u) out[node(1, u)] = in[node(1, u)] * factor_m_[node(1, u)];
  for (int r = 2; r <= last; ++r) {
    const std::size_t k = node(r, 0), above = node(r - 1, 0);
    for (int u = 0; u < width_; ++u) {
      out[k + u] = (in[k + u] + south_[above + u] * out[above + u]) * factor_m_[k + u];
    }
  }
  for (int r = last - 1; r >= 1; --r) {
    const std::size_t k = node(r, 0), below = node(r + 1, 0);
    for (int u = 0; u < width_; ++u) out[k + u] -= factor_c_[k + u] * out[below + u];
  }
}

void ConfidenceMap::solve() {
  // Thomas factorisation of the column chains (off-diagonal a = -south): 1 / pivot and a / pivot.
  const int last = rows_ - 2;
  for (int r = 1; r <= last; ++r) {
    const std::size_t k = node(r, 0), above = node(r - 1, 0);
    for (int u = 0; u < width_; ++u) {
      const double previous = r > 1 ? -south_[above + u] * factor_c_[above + u] : 0.0;
      factor_m_[k + u] = 1.0 / (degree_[k + u] - previous);
      factor_c_[k + u] = (r < last ? -south_[k + u] : 0.0) * factor_m_[k + u];
    }
  }
  precondition(rhs_, z_);
  const double reference = std::sqrt(std::max(dot(rhs_, z_), 1e-300));
  apply(x_, q_);
  for (std::size_t i = 0; i < r_.size(); ++i) r_[i] = rhs_[i] - q_[i];
  precondition(r_, z_);
  p_ = z_;
  double rz = dot(r_, z_);
  iterations_ = 0;
  while (iterations_ < params_.max_iterations &&
         std::sqrt(std::max(rz, 0.0)) > params_.tolerance * reference) {
    apply(p_, q_);
    const double alpha = rz / dot(p_, q_);
    for (std::size_t i = 0; i < x_.size(); ++i) {
      x_[i] += alpha * p_[i];
      r_[i] -= alpha * q_[i];
    }
    precondition(r_, z_);
    const double rz_next = dot(r_, z_);
    const double beta = rz_next / rz;
    for (std::size_t i = 0; i < p_.size(); ++i) p_[i] = z_[i] + beta * p_[i];
    rz = rz_next;
    ++iterations_;
  }
  error_ = std::sqrt(std::max(rz, 0.0)) / reference;
}

void ConfidenceMap::compute(const UsImage& image, std::vector<float>& confidence) {
  if (image.width != width_ || image.height != height_) {
    throw std::invalid_argument("ConfidenceMap::compute: image is " + std::to_string(image.width) +
                                " x " + std::to_string(image.height) + ", expected " +
                                std::to_string(width_) + " x " + std::to_string(height_));
  }
  const int ds = std::max(1, params_.downsample);
  const int w = width_;
  // Graph intensities: rows averaged, normalised to [0, 1], Beer-Lambert attenuated.
  for (int r = 0; r < rows_; ++r) {
    const double attenuation = std::exp(-params_.alpha * r / (rows_ - 1.0));
    for (int u = 0; u < w; ++u) {
      int sum = 0;
      for (int k = 0; k < ds; ++k) sum += image.at(u, r * ds + k);
      g_[node(r, u)] = sum / (255.0 * ds) * attenuation;
    }
  }
  // Raw differences into the weight arrays, their maximum, then the weights.
  double max_diff = 0.0;
  for (int r = 0; r < rows_; ++r) {
    const std::size_t k = node(r, 0), below = node(std::min(r + 1, rows_ - 1), 0);
    const bool has_below = r + 1 < rows_;
    for (int u = 0; u < w; ++u) {
      const double here = g_[k + u];
      east_[k + u] = u + 1 < w ? std::abs(g_[k + u + 1] - here) : -1.0;
      south_[k + u] = has_below ? std::abs(g_[below + u] - here) : -1.0;
      south_east_[k + u] = has_below && u + 1 < w ? std::abs(g_[below + u + 1] - here) : -1.0;
      south_west_[k + u] = has_below && u > 0 ? std::abs(g_[below + u - 1] - here) : -1.0;
      max_diff =
          std::max({max_diff, east_[k + u], south_[k + u], south_east_[k + u], south_west_[k + u]});
    }
  }
  const double scale = max_diff > 0.0 ? params_.beta / max_diff : 0.0;
  const double gamma_h = params_.beta * params_.gamma;
  const double gamma_d = params_.beta * std::sqrt(2.0) * params_.gamma;
  auto toWeight = [&](double& value, double gamma) {
    value = value < 0.0 ? 0.0 : std::exp(-(value * scale + gamma)) + kWeightFloor;
  };
  for (int r = 0; r < rows_; ++r) {
    const std::size_t k = node(r, 0);
    for (int u = 0; u < w; ++u) {
      toWeight(east_[k + u], gamma_h);
      toWeight(south_[k + u], 0.0);
      toWeight(south_east_[k + u], gamma_d);
      toWeight(south_west_[k + u], gamma_d);
    }
  }
  // Degrees (every edge, seeds included) and the source row's pull on graph row 1.
  for (int r = 1; r < rows_ - 1; ++r) {
    const std::size_t k = node(r, 0), up = node(r - 1, 0);
    for (int u = 0; u < w; ++u) {
      degree_[k + u] = east_[k + u] + east_[k + u - 1] + south_[k + u] + south_[up + u] +
                       south_east_[k + u] + south_east_[up + u - 1] + south_west_[k + u] +
                       south_west_[up + u + 1];
      rhs_[k + u] =
          r == 1 ? south_[up + u] + south_east_[up + u - 1] + south_west_[up + u + 1] : 0.0;
    }
  }
  solve();
  warm_ = true;

  // Upsample to the image: linear between graph-row centres; the seed rows are 1 and 0.
  confidence.resize(static_cast<std::size_t>(width_) * height_);
  auto value = [&](int u, int r) {
    if (r <= 0) return 1.0;
    if (r >= rows_ - 1) return 0.0;
    return std::clamp(x_[node(r, u)], 0.0, 1.0);
  };
  for (int v = 0; v < height_; ++v) {
    const double f = std::clamp((v - 0.5 * (ds - 1)) / ds, 0.0, rows_ - 1.0);
    const int r0 = std::min(static_cast<int>(f), rows_ - 2);
    const double t = f - r0;
    for (int u = 0; u < w; ++u) {
      confidence[static_cast<std::size_t>(v) * w + u] =
          static_cast<float>((1.0 - t) * value(u, r0) + t * value(u, r0 + 1));
    }
  }
}

double meanCentralConfidence(const std::vector<float>& confidence, int width, int height,
                             double central_fraction) {
  const int lines = std::max(1, static_cast<int>(std::lround(central_fraction * width)));
  const int first = (width - lines) / 2;
  double sum = 0.0;
  for (int v = 0; v < height; ++v) {
    for (int u = first; u < first + lines; ++u) {
      sum += confidence[static_cast<std::size_t>(v) * width + u];
    }
  }
  return sum / (static_cast<double>(lines) * height);
}

}  // namespace ius::ultrasound
