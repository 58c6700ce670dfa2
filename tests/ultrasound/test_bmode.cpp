// The B-mode simulator against references: Rayleigh speckle statistics in homogeneous gelatine,
// speckle fixed in the phantom (a probe moved by whole lines or samples sees the same pattern
// shifted, another seed an unrelated one), coupling per line (no echo off the tissue, partial
// images for partial contact), the shadow and bright top of a screw, the contrast of grapes and
// olives, the posterior enhancement behind a grape, time-of-flight depth, determinism and no
// allocation per frame. It also writes one PNG per phantom type into <build>/ultrasound_images
// (scan-converted to square 0.1 mm pixels).
#include <algorithm>
#include <cmath>
#include <numeric>

#include <catch2/catch.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "support/alloc_counter.hpp"
#include "ultrasound/bmode/bmode_simulator.hpp"
#include "us_test_support.hpp"

namespace {

using namespace ius;
using ultrasound::BmodeSimulator;
using ultrasound::Phantom;
using ultrasound::UsImage;

board::Ultrasound quietBoard(double noise_db = -120.0) {
  board::Ultrasound us = *ustest::simBoard().ultrasound;
  us.simulation->noise_db = noise_db;
  return us;
}

double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = static_cast<double>(a.size());
  const double ma = std::accumulate(a.begin(), a.end(), 0.0) / n;
  const double mb = std::accumulate(b.begin(), b.end(), 0.0) / n;
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

// Mean envelope over lines [l0, l1) and rows [r0, r1).
double meanEnvelope(const BmodeSimulator& sim, int l0, int l1, int r0, int r1) {
  double sum = 0;
  int n = 0;
  for (int i = l0; i < l1; ++i) {
    for (int v = r0; v < r1; ++v, ++n)
      sum += sim.envelope()[static_cast<std::size_t>(i) * sim.samples() + v];
  }
  return sum / n;
}

void writePicture(const UsImage& image, const std::string& name) {
  const cv::Mat raw(image.height, image.width, CV_8U,
                    const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat square;
  const double pixel = 1.0e-4;  // scan-converted to square 0.1 mm pixels for viewing
  cv::resize(raw, square,
             cv::Size(static_cast<int>(std::lround(image.width * image.spacing_x_m / pixel)),
                      static_cast<int>(std::lround(image.height * image.spacing_y_m / pixel))),
             0, 0, cv::INTER_LINEAR);
  const auto path = ustest::outputDir() / ("us_" + name + ".png");
  REQUIRE(cv::imwrite(path.string(), square));
}

TEST_CASE("homogeneous gelatine speckle follows the Rayleigh law") {
  const Phantom slab(ustest::gelatineSlab());
  BmodeSimulator sim(quietBoard(), slab);
  UsImage image;
  std::vector<double> values;
  // Probe positions 25 mm apart: independent speckle, fully developed in every frame.
  for (int k = 0; k < 6; ++k) {
    sim.render(ustest::probeDown(Eigen::Vector3d(-0.06 + 0.025 * k, 0.01 * k, 0.078)), {}, image);
    for (int i = 4; i < sim.lines() - 4; ++i) {
      for (int v = 40; v < sim.samples() - 10; ++v) {
        values.push_back(sim.envelope()[static_cast<std::size_t>(i) * sim.samples() + v]);
      }
    }
  }
  const double n = static_cast<double>(values.size());
  const double mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double var = 0, m2 = 0;
  for (double e : values) {
    var += (e - mean) * (e - mean);
    m2 += e * e;
  }
  const double sd = std::sqrt(var / n);
  INFO("mean " << mean << " sd " << sd);
  // Rayleigh: mean / sd = sqrt(pi / (4 - pi)) = 1.913, E[e^2] / E[e]^2 = 4 / pi.
  CHECK(mean / sd == Approx(1.913).margin(0.05));
  CHECK(m2 / n / (mean * mean) == Approx(4.0 / M_PI).margin(0.02));
  // TGC compensates gelatine's attenuation: the level is flat with depth (within 1.5 dB).
  const double top = meanEnvelope(sim, 4, 124, 50, 150);
  const double bottom = meanEnvelope(sim, 4, 124, 400, 500);
  CHECK(std::abs(20 * std::log10(bottom / top)) < 1.5);
}

TEST_CASE("speckle is fixed in the phantom frame") {
  const Phantom slab(ustest::gelatineSlab());
  BmodeSimulator sim(quietBoard(), slab);
  UsImage image;
  const Eigen::Isometry3d pose = ustest::probeDown(Eigen::Vector3d(0.0, 0.0, 0.078));
  sim.render(pose, {}, image);
  const std::vector<float> first = sim.envelope();
  const double pitch = sim.lineX(1) - sim.lineX(0);
  const double dz = ustest::simBoard().ultrasound->probe.depth_m / sim.samples();
  const int n = sim.samples();
  SECTION("the probe moved by 10 lines along its array") {
    Eigen::Isometry3d moved = pose;
    moved.translation() += pose.linear().col(0) * 10 * pitch;
    sim.render(moved, {}, image);
    std::vector<double> a, b;
    for (int i = 0; i + 10 < sim.lines(); ++i) {
      for (int v = 40; v < n - 10; ++v) {
        a.push_back(first[static_cast<std::size_t>(i + 10) * n + v]);
        b.push_back(sim.envelope()[static_cast<std::size_t>(i) * n + v]);
      }
    }
    CHECK(correlation(a, b) > 0.95);
  }
  SECTION("the probe pressed 20 samples deeper") {
    Eigen::Isometry3d moved = pose;
    moved.translation() += pose.linear().col(2) * 20 * dz;
    sim.render(moved, {}, image);
    std::vector<double> a, b;
    for (int i = 0; i < sim.lines(); ++i) {
      for (int v = 40; v + 20 < n; ++v) {
        a.push_back(first[static_cast<std::size_t>(i) * n + v + 20]);
        b.push_back(sim.envelope()[static_cast<std::size_t>(i) * n + v]);
      }
    }
    CHECK(correlation(a, b) > 0.95);
  }
  SECTION("another scatterer seed") {
    board::Ultrasound other = quietBoard();
    other.simulation->seed += 1;
    BmodeSimulator sim2(other, slab);
    sim2.render(pose, {}, image);
    std::vector<double> a, b;
    for (std::size_t k = 0; k < first.size(); ++k) {
      if (static_cast<int>(k % n) < 40) continue;
      a.push_back(first[k]);
      b.push_back(sim2.envelope()[k]);
    }
    CHECK(std::abs(correlation(a, b)) < 0.05);
  }
}

// Rows of line i where the envelope peaks within [r0, r1).
int peakRow(const BmodeSimulator& sim, int line, int r0, int r1) {
  const float* e = &sim.envelope()[static_cast<std::size_t>(line) * sim.samples()];
  return static_cast<int>(std::max_element(e + r0, e + r1) - e);
}

TEST_CASE("lines off the tissue keep only noise and the lens reverberation") {
  const Phantom slab(ustest::gelatineSlab(0.08));
  const board::Ultrasound us = quietBoard(-45.0);
  BmodeSimulator sim(us, slab);
  UsImage image;
  const double dz = us.probe.depth_m / sim.samples();
  SECTION("the probe 5 mm above the tissue") {
    const Eigen::Isometry3d pose = ustest::probeDown(Eigen::Vector3d(0, 0, 0.085));
    std::vector<double> coupling;
    sim.couplingFromPhantom(pose, coupling);
    CHECK(std::all_of(coupling.begin(), coupling.end(), [](double c) { return c == 0.0; }));
    sim.render(pose, {}, image);
    const int below = static_cast<int>(0.010 / dz);
    // Noise only: its rms (-45 dB) times the TGC, far below gelatine's unit speckle.
    CHECK(meanEnvelope(sim, 0, sim.lines(), below, sim.samples()) < 0.1);
    // The reverberation bands near the face: above speckle level, coherent across the lines.
    const int band = peakRow(sim, 64, 2, below);
    CHECK(sim.envelope()[64 * sim.samples() + band] > 5.0);
    CHECK(peakRow(sim, 10, 2, below) == band);
    CHECK(image.at(64, static_cast<int>(0.03 / dz)) < 40);
  }
  SECTION("tilted: the part of the face in contact images the tissue") {
    // 8 deg about the elevation axis, the face centre 1 mm above: one end presses in.
    Eigen::Isometry3d pose = ustest::probeDown(Eigen::Vector3d(0, 0, 0.081));
    pose.linear() =
        pose.linear() * Eigen::AngleAxisd(0.14, Eigen::Vector3d::UnitY()).toRotationMatrix();
    std::vector<double> coupling;
    sim.couplingFromPhantom(pose, coupling);
    int coupled = 0, uncoupled = 0;
    for (int i = 0; i < sim.lines(); ++i) {
      // The element's height above the tissue along the beam, analytically.
      const Eigen::Vector3d o = pose * Eigen::Vector3d(sim.lineX(i), 0, 0);
      const double gap = (o.z() - 0.08) / std::abs(pose.linear().col(2).z());
      if (gap < 0.0) CHECK(coupling[i] == 1.0);
      if (gap > us.simulation->coupling_gap_m + 0.0003) CHECK(coupling[i] == 0.0);
    }
    sim.render(pose, {}, image);
    const int r0 = static_cast<int>(0.012 / dz), r1 = sim.samples() - 10;
    for (int i = 3; i < sim.lines() - 3; ++i) {
      const bool on = coupling[i - 3] == 1.0 && coupling[i + 3] == 1.0;
      const bool off = coupling[i - 3] == 0.0 && coupling[i + 3] == 0.0;
      const double level = meanEnvelope(sim, i, i + 1, r0, r1);
      if (on) {
        ++coupled;
        CHECK(level > 0.6);
      }
      if (off) {
        ++uncoupled;
        CHECK(level < 0.1);
      }
    }
    CHECK(coupled > 20);
    CHECK(uncoupled > 20);
  }
}

TEST_CASE("a screw gives a bright top at its true depth and a shadow") {
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(quietBoard(), phantom);
  UsImage image;
  const Eigen::Isometry3d pose = ustest::probeOnSurface(phantom, 0.036, 0.0, 0.0, 0.003);
  sim.render(pose, {}, image);
  int screw = 0;
  while (phantom.inclusion(screw).name != "screw_1") ++screw;
  const double dz = ustest::simBoard().ultrasound->probe.depth_m / sim.samples();
  std::vector<int> through, beside;
  double far = 0;
  for (int i = 0; i < sim.lines(); ++i) {
    const Eigen::Vector3d o = pose * Eigen::Vector3d(sim.lineX(i), 0, 0);
    double t0 = 0, t1 = 0;
    if (phantom.intersectInclusion(screw, o, pose.linear().col(2), t0, t1)) {
      if (t1 - t0 < 0.003) continue;  // grazing lines
      through.push_back(i);
      far = std::max(far, t1);
      // Gelatine at 1540 m/s above it: the screen depth is the true one.
      const int row = peakRow(sim, i, 5, sim.samples());
      CHECK(std::abs(row * dz - t0) < 2 * dz);
      CHECK(sim.envelope()[static_cast<std::size_t>(i) * sim.samples() + row] > 10.0);
    } else if (i > 8 && i < 100) {
      beside.push_back(i);
    }
  }
  REQUIRE(through.size() >= 6);
  const int r0 = static_cast<int>(far / dz) + 10;
  double shadow = 0, next_to = 0;
  for (int i : through)
    shadow += meanEnvelope(sim, i, i + 1, r0, sim.samples() - 10) / through.size();
  for (int i : beside)
    next_to += meanEnvelope(sim, i, i + 1, r0, sim.samples() - 10) / beside.size();
  INFO("shadow " << shadow << " beside " << next_to);
  CHECK(20 * std::log10(shadow / next_to) < -30.0);
}

TEST_CASE("inclusions differ from gelatine by their echogenicity") {
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(quietBoard(), phantom);
  UsImage image;
  const double dz = ustest::simBoard().ultrasound->probe.depth_m / sim.samples();
  for (const char* name : {"grape_1", "olive_1", "blueberry_1"}) {
    int index = 0;
    while (phantom.inclusion(index).name != name) ++index;
    const Eigen::Vector3d c = phantom.inclusionCentroid(index);
    const Eigen::Isometry3d pose = ustest::probeOnSurface(phantom, c.x(), c.y(), 0.0, 0.003);
    sim.render(pose, {}, image);
    // Pixels whose truth point is inside (1 mm from the wall) against gelatine 2-3 mm above the
    // inclusion (nearly the same attenuation path, clear of the wall's specular echo).
    double inside = 0, above = 0;
    int n_in = 0, n_above = 0;
    for (int i = 0; i < sim.lines(); ++i) {
      for (int v = 20; v < sim.samples(); ++v) {
        const Eigen::Vector3d p = pose * Eigen::Vector3d(sim.lineX(i), 0, v * dz);
        const Eigen::Vector3d q = pose * Eigen::Vector3d(sim.lineX(i), 0, (v + 10) * dz);
        const Eigen::Vector3d r = pose * Eigen::Vector3d(sim.lineX(i), 0, (v + 30) * dz);
        const Eigen::Vector3d shallower = pose * Eigen::Vector3d(sim.lineX(i), 0, (v - 10) * dz);
        const float e = sim.envelope()[static_cast<std::size_t>(i) * sim.samples() + v];
        if (phantom.inclusionAt(q) == index && phantom.inclusionAt(shallower) == index &&
            phantom.inclusionAt(p) == index) {
          inside += e * e;
          ++n_in;
        } else if (phantom.regionAt(p) == Phantom::kBody && phantom.regionAt(q) == Phantom::kBody &&
                   phantom.inclusionAt(r) == index) {  // 2-3 mm above: clear of its wall echo
          above += e * e;
          ++n_above;
        }
      }
    }
    REQUIRE(n_in > 200);
    REQUIRE(n_above > 50);
    const double ratio = (inside / n_in) / (above / n_above);  // backscatter intensity
    const double expected =
        phantom.material(index)->echogenicity / phantom.material(Phantom::kBody)->echogenicity;
    INFO(name << ": intensity ratio " << ratio << " expected about " << expected);
    CHECK(std::abs(10 * std::log10(ratio / expected)) < 2.5);
  }
}

TEST_CASE("behind a grape the tissue is brighter by the attenuation it spares") {
  // A grape attenuates less than gelatine (0.1 against 0.2 dB/(cm MHz)) and reflects little
  // (R ~ 0.04): the tissue behind it is brighter (posterior enhancement) by the round-trip
  // attenuation difference along its chord, never darker. Lines through the grape's middle
  // (chord > 12 mm) against coupled lines that miss every inclusion, 3-10 mm behind its far wall.
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(quietBoard(), phantom);
  int grape = 0;
  while (phantom.inclusion(grape).name != "grape_1") ++grape;
  const Eigen::Vector3d c = phantom.inclusionCentroid(grape);
  const Eigen::Isometry3d pose = ustest::probeOnSurface(phantom, c.x(), c.y(), 0.0, 0.003);
  UsImage image;
  sim.render(pose, {}, image);
  const double dz = ustest::simBoard().ultrasound->probe.depth_m / sim.samples();
  const Eigen::Vector3d beam = pose.linear().col(2);
  double behind = 0, beside = 0, chord_sum = 0;
  int n_behind = 0, n_beside = 0, lines_behind = 0;
  double far_wall = 0;
  for (int i = 0; i < sim.lines(); ++i) {
    const Eigen::Vector3d o = pose * Eigen::Vector3d(sim.lineX(i), 0, 0);
    double t0 = 0, t1 = 0;
    if (phantom.intersectInclusion(grape, o, beam, t0, t1) && t1 - t0 > 0.012) {
      far_wall = std::max(far_wall, t1);
      chord_sum += t1 - t0;
      ++lines_behind;
    }
  }
  REQUIRE(lines_behind >= 10);
  const int r0 = static_cast<int>((far_wall + 0.003) / dz),
            r1 = static_cast<int>((far_wall + 0.010) / dz);
  REQUIRE(r1 < sim.samples());
  for (int i = 0; i < sim.lines(); ++i) {
    const Eigen::Vector3d o = pose * Eigen::Vector3d(sim.lineX(i), 0, 0);
    double t0 = 0, t1 = 0;
    const bool through = phantom.intersectInclusion(grape, o, beam, t0, t1) && t1 - t0 > 0.012;
    bool misses = true;
    for (int k = 0; k < phantom.inclusionCount(); ++k) {
      double a = 0, b = 0;
      misses &= !(phantom.intersectInclusion(k, o, beam, a, b) && b > 0.0);
    }
    for (int v = r0; v < r1; ++v) {
      const float e = sim.envelope()[static_cast<std::size_t>(i) * sim.samples() + v];
      if (through) {
        behind += e * e;
        ++n_behind;
      } else if (misses) {
        beside += e * e;
        ++n_beside;
      }
    }
  }
  REQUIRE(n_beside > 1000);
  const double gain_db = 10 * std::log10((behind / n_behind) / (beside / n_beside));
  const double f0_mhz = ustest::simBoard().ultrasound->probe.centre_frequency_hz * 1e-6;
  const double chord_cm = chord_sum / lines_behind * 100.0;
  const double expected_db = 2.0 * (0.2 - 0.1) * f0_mhz * chord_cm;  // round trip
  INFO("behind the grape " << gain_db << " dB, expected about " << expected_db << " dB");
  CHECK(gain_db > 0.0);
  CHECK(std::abs(gain_db - expected_db) < 1.5);
}

TEST_CASE("screen depth is the time of flight at 1540 m/s") {
  board::UsPhantom slow = ustest::gelatineSlab(0.03);
  slow.materials[slow.body_material].speed_of_sound_m_s = 1440.0;
  const Phantom slab(slow);
  BmodeSimulator sim(quietBoard(), slab);
  UsImage image;
  sim.render(ustest::probeDown(Eigen::Vector3d(0, 0, 0.03)), {}, image);
  // The table (z = 0) lies 30 mm below the face; on the screen at 30 mm x 1540 / 1440.
  const double dz = ustest::simBoard().ultrasound->probe.depth_m / sim.samples();
  const int expected = static_cast<int>(std::lround(0.03 * 1540.0 / 1440.0 / dz));
  CHECK(std::abs(peakRow(sim, 64, 100, sim.samples()) - expected) <= 1);
}

TEST_CASE("rendering is deterministic and does not allocate per frame") {
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(*ustest::simBoard().ultrasound, phantom);
  UsImage a, b;
  const Eigen::Isometry3d pose = ustest::probeOnSurface(phantom, 0.036, 0.0, 0.0, 0.003);
  sim.render(pose, {}, a, 7);
  b = a;
  std::size_t allocations = 0;
  {
    ius::testing::AllocationCounter counter;
    sim.render(pose, {}, b, 7);  // into an image of the right size
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(a.pixels == b.pixels);
  sim.render(pose, {}, b, 8);  // the next frame: new noise, same speckle
  CHECK(a.pixels != b.pixels);
}

TEST_CASE("one picture per phantom type") {
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(*ustest::simBoard().ultrasound, phantom);
  UsImage image;
  const Eigen::Vector3d crown = geometry::BrainDome().levelCrown();
  struct Shot {
    const char* name;
    Eigen::Isometry3d pose;
  };
  // Pressed 3 mm (about 1 N on the board's tissue): a rigid face bridges the sulci otherwise.
  const double press = 0.003;
  const std::vector<Shot> shots = {
      {"gelatine", ustest::probeOnSurface(phantom, 0.0, -0.047, 0.0, press)},
      {"olive", ustest::probeOnSurface(phantom, -0.012, 0.010, 0.5, press)},
      {"grape", ustest::probeOnSurface(phantom, 0.020, 0.018, 1.0, press)},
      {"blueberry", ustest::probeOnSurface(phantom, 0.004, -0.002, 0.0, press)},
      {"screw", ustest::probeOnSurface(phantom, 0.036, 0.0, 0.0, press)},
      {"partial_coupling", ustest::probeOnSurface(phantom, crown.x(), crown.y(), 0.0, 0.003, 0.2)},
  };
  for (const Shot& shot : shots) {
    sim.render(shot.pose, {}, image);
    REQUIRE(image.width == 128);
    REQUIRE(image.height == 512);
    writePicture(image, shot.name);
  }
}

}  // namespace
