#include "ultrasound/bmode/bmode_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace ius::ultrasound {

namespace {

// Coupling gel (water-like) and air: the media outside the tissue.
constexpr double kGelSpeed = 1540.0, kGelDensity = 1000.0;
constexpr double kAirSpeed = 343.0, kAirDensity = 1.2;
constexpr int kElevationLayers = 4;
constexpr double kSurfaceStepM = 5.0e-4;  // marching step for the dome surface along a line
constexpr int kReverberations = 12;
constexpr double kReverberationDecay = 0.5;

std::vector<float> gaussianKernel(double sigma_samples) {
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma_samples)));
  std::vector<float> kernel(2 * radius + 1);
  double norm = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    const double g = std::exp(-0.5 * i * i / (sigma_samples * sigma_samples));
    kernel[i + radius] = static_cast<float>(g);
    norm += g * g;
  }
  for (auto& k : kernel) k = static_cast<float>(k / std::sqrt(norm));  // unit L2
  return kernel;
}

inline std::uint32_t latticeHash(const Eigen::Vector3d& p, std::uint64_t seed) {
  constexpr double inv = 1.0 / BmodeSimulator::kLatticeM;
  constexpr double offset = 1 << 22;  // keeps the coordinates positive: truncation = floor
  const auto ix = static_cast<std::uint64_t>(p.x() * inv + offset + 0.5);
  const auto iy = static_cast<std::uint64_t>(p.y() * inv + offset + 0.5);
  const auto iz = static_cast<std::uint64_t>(p.z() * inv + offset + 0.5);
  std::uint64_t h =
      ix * 0x9E3779B97F4A7C15ull ^ iy * 0xC2B2AE3D27D4EB4Full ^ iz * 0x165667B19E3779F9ull ^ seed;
  h ^= h >> 29;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 32;
  return static_cast<std::uint32_t>(h);
}

struct Medium {
  double speed = kGelSpeed;
  double impedance = kGelSpeed * kGelDensity;
  double attenuation = 0.0;  // dB/(cm MHz)
  double amplitude = 0.0;    // sqrt(echogenicity)
};

Medium mediumOf(const board::UsMaterial& m) {
  return {m.speed_of_sound_m_s, m.speed_of_sound_m_s * m.density_kg_m3, m.attenuation_db_per_cm_mhz,
          std::sqrt(m.echogenicity)};
}

}  // namespace

BmodeSimulator::BmodeSimulator(const board::Ultrasound& us, const Phantom& phantom)
    : phantom_(phantom), probe_(us.probe), display_(us.display) {
  if (!us.simulation) {
    throw std::invalid_argument(
        "ultrasound.simulation: missing (expected the simulator's section)");
  }
  sim_ = *us.simulation;
  lines_ = probe_.lines;
  samples_ = display_.height;
  pitch_ = probe_.aperture_m / lines_;
  dz_ = probe_.depth_m / samples_;
  lateral_kernel_ = gaussianKernel(sim_.psf_sigma_lateral_m / pitch_);
  axial_kernel_ = gaussianKernel(sim_.psf_sigma_axial_m / dz_);
  const double peak =
      lateral_kernel_[lateral_kernel_.size() / 2] * axial_kernel_[axial_kernel_.size() / 2];
  echo_scale_ = std::pow(10.0, kReflectorDb / 20.0) / peak;

  // The scatterer table: 64k unit-variance circular complex Gaussian values, fixed by the seed.
  std::mt19937_64 rng(sim_.seed * 0x9E3779B97F4A7C15ull + 12345);
  table_.resize(1 << 16);
  for (auto& v : table_) {
    const double u1 = (static_cast<double>(rng() >> 11) + 0.5) * 0x1.0p-53;
    const double u2 = static_cast<double>(rng() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-std::log(u1));  // E|v|^2 = 1
    v = std::complex<float>(static_cast<float>(r * std::cos(2 * std::numbers::pi * u2)),
                            static_cast<float>(r * std::sin(2 * std::numbers::pi * u2)));
  }
  tgc_gain_.resize(samples_);
  const auto& tgc = display_.tgc_db;
  for (int v = 0; v < samples_; ++v) {
    const double f = static_cast<double>(v) / std::max(1, samples_ - 1) * (tgc.size() - 1);
    const auto k = std::min(static_cast<std::size_t>(f), tgc.size() - 2);
    const double db = tgc[k] + (f - k) * (tgc[k + 1] - tgc[k]) + display_.gain_db;
    tgc_gain_[v] = static_cast<float>(std::pow(10.0, db / 20.0));
  }
  field_.assign(static_cast<std::size_t>(lines_) * samples_, {});
  scratch_.assign(field_.size(), {});
  envelope_.assign(field_.size(), 0.0f);
  boundaries_.reserve(64);
  coupling_.reserve(lines_);
}

void BmodeSimulator::couplingFromPhantom(const Eigen::Isometry3d& phantom_T_probe,
                                         std::vector<double>& coupling) const {
  coupling.resize(lines_);
  const Eigen::Vector3d beam = phantom_T_probe.linear().col(2);
  constexpr int kSamples = 5;
  for (int i = 0; i < lines_; ++i) {
    int coupled = 0;
    for (int s = 0; s < kSamples; ++s) {
      const double y = (s / (kSamples - 1.0) - 0.5) * kElementHeightM;
      const Eigen::Vector3d p = phantom_T_probe * Eigen::Vector3d(lineX(i), y, 0.0);
      if (phantom_.insideBody(p + sim_.coupling_gap_m * beam)) ++coupled;
    }
    coupling[i] = static_cast<double>(coupled) / kSamples;
  }
}

void BmodeSimulator::addEcho(int line, double depth, double amplitude) {
  const double f = depth / dz_;
  const int v = static_cast<int>(std::floor(f));
  if (v < 0 || v + 1 >= samples_) return;
  const double w = f - v;
  std::complex<float>* column = &field_[static_cast<std::size_t>(line) * samples_];
  column[v] += static_cast<float>(amplitude * echo_scale_ * (1.0 - w));
  column[v + 1] += static_cast<float>(amplitude * echo_scale_ * w);
}

void BmodeSimulator::traceLine(int line, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                               const Eigen::Vector3d& ey, double coupling) {
  const double t_max = 1.2 * probe_.depth_m;
  boundaries_.clear();
  // The body's top surface: sign changes of (inside) along the line, refined by bisection.
  if (phantom_.description().body == board::UsBody::kSlab) {
    if (std::abs(d.z()) > 1e-12) {
      const double t = (phantom_.description().height_m - o.z()) / d.z();
      if (t > 0.0 && t < t_max) boundaries_.push_back({t, Phantom::kBody});
    }
  } else {
    auto inside = [&](double t) {
      const Eigen::Vector3d p = o + t * d;
      return p.z() <= phantom_.surfaceHeight(p.x(), p.y());  // NaN: outside
    };
    bool previous = inside(0.0);
    for (double t = kSurfaceStepM; t < t_max + kSurfaceStepM; t += kSurfaceStepM) {
      const bool now = inside(t);
      if (now != previous) {
        double lo = t - kSurfaceStepM, hi = t;
        for (int k = 0; k < 14; ++k) {
          const double mid = 0.5 * (lo + hi);
          (inside(mid) == previous ? lo : hi) = mid;
        }
        boundaries_.push_back({0.5 * (lo + hi), Phantom::kBody});
        previous = now;
      }
    }
  }
  if (std::abs(d.z()) > 1e-12) {
    const double t = -o.z() / d.z();
    if (t > 0.0 && t < t_max) boundaries_.push_back({t, Phantom::kSupport});
  }
  for (int i = 0; i < phantom_.inclusionCount(); ++i) {
    double t0 = 0, t1 = 0;
    if (!phantom_.intersectInclusion(i, o, d, t0, t1)) continue;
    if (t0 > 0.0 && t0 < t_max) boundaries_.push_back({t0, i});
    if (t1 > 0.0 && t1 < t_max) boundaries_.push_back({t1, i});
  }
  std::sort(boundaries_.begin(), boundaries_.end(),
            [](const Boundary& a, const Boundary& b) { return a.t < b.t; });

  const Medium gel{kGelSpeed, kGelSpeed * kGelDensity, 0.0, 0.0};
  bool entered = false;
  auto mediumAt = [&](double t) {
    const int region = phantom_.regionAt(o + t * d);
    if (region == Phantom::kOutside) {
      if (!entered) return gel;
      return Medium{kAirSpeed, kAirSpeed * kAirDensity, 1000.0, 0.0};
    }
    entered = true;
    return mediumOf(*phantom_.material(region));
  };

  double elevation_weight[kElevationLayers];
  double elevation_offset[kElevationLayers];
  double norm = 0.0;
  for (int l = 0; l < kElevationLayers; ++l) {
    elevation_offset[l] = (l - 0.5 * (kElevationLayers - 1)) * sim_.psf_sigma_elevation_m;
    const double y = elevation_offset[l] / sim_.psf_sigma_elevation_m;
    elevation_weight[l] = std::exp(-0.5 * y * y);
    norm += elevation_weight[l] * elevation_weight[l];
  }
  for (double& w : elevation_weight) w /= std::sqrt(norm);

  std::complex<float>* column = &field_[static_cast<std::size_t>(line) * samples_];
  const double f0_mhz = probe_.centre_frequency_hz * 1e-6;
  double amplitude = coupling;  // round-trip amplitude reaching the current point
  double t_start = 0.0, depth_start = 0.0;
  Medium medium =
      mediumAt(boundaries_.empty() ? 0.5 * t_max : 0.5 * std::min(boundaries_[0].t, t_max));
  int v = 0;
  for (std::size_t k = 0; k <= boundaries_.size() && v < samples_ && amplitude > 1e-6; ++k) {
    const double t_end = k < boundaries_.size() ? boundaries_[k].t : 1e9;
    const double screen_per_metre = kReferenceSpeed / medium.speed;
    const double depth_end = depth_start + (t_end - t_start) * screen_per_metre;
    // Amplitude decay per sample of screen depth, round trip.
    const double metres_per_sample = dz_ / screen_per_metre;
    const double decay =
        std::pow(10.0, -2.0 * medium.attenuation * f0_mhz * metres_per_sample * 100.0 / 20.0);
    double a =
        amplitude * std::pow(10.0, -2.0 * medium.attenuation * f0_mhz *
                                       ((v * dz_ - depth_start) / screen_per_metre) * 100.0 / 20.0);
    for (; v < samples_ && v * dz_ < depth_end; ++v) {
      if (medium.amplitude > 0.0) {
        const double t = t_start + (v * dz_ - depth_start) / screen_per_metre;
        const Eigen::Vector3d p = o + t * d;
        std::complex<float> s = 0.0f;
        for (int l = 0; l < kElevationLayers; ++l) {
          const std::uint32_t h = latticeHash(p + elevation_offset[l] * ey, sim_.seed);
          s += static_cast<float>(elevation_weight[l]) * table_[h & 0xFFFF];
        }
        column[v] = static_cast<float>(a * medium.amplitude) * s;
      }
      a *= decay;
    }
    if (k == boundaries_.size()) break;
    // Attenuation up to the boundary, then its echo and the transmission past it.
    amplitude *=
        std::pow(10.0, -2.0 * medium.attenuation * f0_mhz * (t_end - t_start) * 100.0 / 20.0);
    const Boundary& b = boundaries_[k];
    const double t_next = k + 1 < boundaries_.size() ? boundaries_[k + 1].t : t_end + 1e-3;
    const Medium next = mediumAt(0.5 * (t_end + t_next));
    const double reflection =
        (next.impedance - medium.impedance) / (next.impedance + medium.impedance);
    const Eigen::Vector3d p = o + t_end * d;
    Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
    if (b.source >= 0) normal = phantom_.inclusionNormal(b.source, p);
    if (b.source == Phantom::kBody) normal = phantom_.surfaceNormal(p.x(), p.y());
    const double c = std::abs(normal.dot(d));
    // Specular (cos^4 of the incidence) plus a diffuse part from the rough interface.
    addEcho(line, depth_end, amplitude * reflection * (0.15 + 0.85 * c * c * c * c));
    amplitude *= 1.0 - reflection * reflection;
    medium = next;
    t_start = t_end;
    depth_start = depth_end;
  }
}

void BmodeSimulator::convolve() {
  const int lr = static_cast<int>(lateral_kernel_.size() / 2);
  const int ar = static_cast<int>(axial_kernel_.size() / 2);
  // Axial (contiguous along each line) into scratch_.
  for (int i = 0; i < lines_; ++i) {
    const std::complex<float>* in = &field_[static_cast<std::size_t>(i) * samples_];
    std::complex<float>* out = &scratch_[static_cast<std::size_t>(i) * samples_];
    for (int v = 0; v < samples_; ++v) {
      std::complex<float> acc = 0.0f;
      const int lo = std::max(-ar, -v), hi = std::min(ar, samples_ - 1 - v);
      for (int j = lo; j <= hi; ++j) acc += axial_kernel_[j + ar] * in[v + j];
      out[v] = acc;
    }
  }
  // Lateral (across lines) back into field_.
  for (int i = 0; i < lines_; ++i) {
    std::complex<float>* out = &field_[static_cast<std::size_t>(i) * samples_];
    std::fill(out, out + samples_, std::complex<float>(0.0f));
    const int lo = std::max(-lr, -i), hi = std::min(lr, lines_ - 1 - i);
    for (int j = lo; j <= hi; ++j) {
      const float w = lateral_kernel_[j + lr];
      const std::complex<float>* in = &scratch_[static_cast<std::size_t>(i + j) * samples_];
      for (int v = 0; v < samples_; ++v) out[v] += w * in[v];
    }
  }
}

void BmodeSimulator::compress(UsImage& image, std::uint64_t frame_index) {
  // Electronic noise (before TGC, so it grows with depth), redrawn per frame.
  const float noise = static_cast<float>(std::pow(10.0, sim_.noise_db / 20.0));
  std::uint64_t state = (sim_.seed + 1) * 0xD1B54A32D192ED03ull ^ (frame_index + 1) * 0x9E37ull;
  for (std::size_t n = 0; n < field_.size(); ++n) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    const std::complex<float> iq = field_[n] + noise * table_[(state >> 20) & 0xFFFF];
    envelope_[n] = std::abs(iq) * tgc_gain_[n % samples_];
  }
  const int width = display_.width;
  image.width = width;
  image.height = samples_;
  image.spacing_x_m = probe_.aperture_m / width;
  image.spacing_y_m = dz_;
  image.pixels.resize(static_cast<std::size_t>(width) * samples_);
  const float range = static_cast<float>(display_.dynamic_range_db);
  const float floor_db = static_cast<float>(kWhiteDb - display_.dynamic_range_db);
  for (int u = 0; u < width; ++u) {
    // The column's position in lines (equal when width == lines).
    const double x = (u - 0.5 * (width - 1)) * image.spacing_x_m;
    const double f = std::clamp(x / pitch_ + 0.5 * (lines_ - 1), 0.0, lines_ - 1.0);
    const int i0 = std::min(static_cast<int>(f), lines_ - 2);
    const float w = static_cast<float>(f - i0);
    const float* e0 = &envelope_[static_cast<std::size_t>(i0) * samples_];
    const float* e1 = e0 + samples_;
    for (int v = 0; v < samples_; ++v) {
      const float e = (1.0f - w) * e0[v] + w * e1[v];
      const float db = 20.0f * std::log10(std::max(e, 1e-12f));
      const float level = std::clamp((db - floor_db) / range, 0.0f, 1.0f);
      image.pixels[static_cast<std::size_t>(v) * width + u] =
          static_cast<std::uint8_t>(255.0f * level + 0.5f);
    }
  }
}

void BmodeSimulator::render(const Eigen::Isometry3d& phantom_T_probe,
                            std::span<const double> coupling, UsImage& image,
                            std::uint64_t frame_index) {
  if (coupling.empty()) {
    couplingFromPhantom(phantom_T_probe, coupling_);
    coupling = coupling_;
  }
  if (static_cast<int>(coupling.size()) != lines_) {
    throw std::invalid_argument("BmodeSimulator::render: coupling has " +
                                std::to_string(coupling.size()) + " values, expected " +
                                std::to_string(lines_) + " (one per line)");
  }
  std::fill(field_.begin(), field_.end(), std::complex<float>(0.0f));
  const Eigen::Vector3d beam = phantom_T_probe.linear().col(2);
  const Eigen::Vector3d elevation = phantom_T_probe.linear().col(1);
  for (int i = 0; i < lines_; ++i) {
    const double c = std::clamp(coupling[i], 0.0, 1.0);
    if (c > 0.0) {
      traceLine(i, phantom_T_probe * Eigen::Vector3d(lineX(i), 0.0, 0.0), beam, elevation, c);
    }
    // Lens reverberation: strong against air, faint against coupled tissue.
    const double strength = 0.3 * (1.0 - c) + 0.01 * c;
    double a = strength;
    for (int k = 1; k <= kReverberations; ++k) {
      a *= kReverberationDecay;
      addEcho(i, k * sim_.reverberation_spacing_m, a);
    }
  }
  convolve();
  compress(image, frame_index);
}

}  // namespace ius::ultrasound
