// Confidence maps (Karamalis random walk) and the paper's scan-line measure: the analytic
// homogeneous case, an independent direct solve of the same graph, and rendered frames (near
// zero on lines without contact, a drop in the shadow under a screw), the warm start, and what
// the scan-line measure gives with each normalisation.
#include <cmath>

#include <Eigen/SparseCholesky>
#include <catch2/catch.hpp>

#include "ultrasound/bmode/bmode_simulator.hpp"
#include "ultrasound/confidence/confidence_map.hpp"
#include "ultrasound/confidence/scan_line_measure.hpp"
#include "us_test_support.hpp"

namespace {

using namespace ius;
using ultrasound::BmodeSimulator;
using ultrasound::ConfidenceMap;
using ultrasound::Phantom;
using ultrasound::UsImage;

const board::Ultrasound& us() {
  return *ustest::simBoard().ultrasound;
}

// The same graph, written out independently and solved directly (LDL^T), at full resolution.
std::vector<double> directConfidence(const UsImage& image, const board::UsConfidence& p) {
  const int w = image.width, h = image.height;
  std::vector<double> g(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      g[v * w + u] = image.at(u, v) / 255.0 * std::exp(-p.alpha * v / (h - 1.0));
  double max_diff = 0;
  const int du[4] = {1, 0, 1, -1}, dv[4] = {0, 1, 1, 1};
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu >= 0 && uu < w && vv < h)
          max_diff = std::max(max_diff, std::abs(g[vv * w + uu] - g[v * w + u]));
      }
  const int n = w * (h - 2);
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u)
      for (int k = 0; k < 4; ++k) {
        const int uu = u + du[k], vv = v + dv[k];
        if (uu < 0 || uu >= w || vv >= h) continue;
        const double gamma = k == 0 ? p.gamma : k == 1 ? 0.0 : std::sqrt(2.0) * p.gamma;
        const double e =
            std::exp(-p.beta * (std::abs(g[vv * w + uu] - g[v * w + u]) / max_diff + gamma)) + 1e-6;
        const int a = (v - 1) * w + u, c = (vv - 1) * w + uu;
        const bool a_free = v > 0 && v<h - 1, c_free = vv> 0 && vv < h - 1;
        if (a_free) t.emplace_back(a, a, e);
        if (c_free) t.emplace_back(c, c, e);
        if (a_free && c_free) {
          t.emplace_back(a, c, -e);
          t.emplace_back(c, a, -e);
        }
        if (a_free && vv == 0) b[a] += e;
        if (c_free && v == 0) b[c] += e;
      }
  Eigen::SparseMatrix<double> L(n, n);
  L.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(L);
  const Eigen::VectorXd x = solver.solve(b);
  std::vector<double> out(static_cast<std::size_t>(w) * h, 0.0);
  for (int u = 0; u < w; ++u) out[u] = 1.0;
  for (int k = 0; k < n; ++k) out[w + k] = x[k];
  return out;
}

UsImage render(const Eigen::Isometry3d& pose, BmodeSimulator& sim) {
  UsImage image;
  sim.render(pose, {}, image);
  return image;
}

double regionMean(const std::vector<float>& map, int w, const std::vector<int>& columns, int r0,
                  int r1) {
  double sum = 0;
  int n = 0;
  for (int u : columns)
    for (int v = r0; v < r1; ++v, ++n) sum += map[static_cast<std::size_t>(v) * w + u];
  return n ? sum / n : 0.0;
}

TEST_CASE("confidence of a homogeneous image is the linear depth ramp") {
  board::UsConfidence p = us().confidence;
  p.alpha = 0.0;  // no attenuation: every vertical edge alike
  p.downsample = 1;
  p.tolerance = 1e-8;
  p.max_iterations = 5000;
  UsImage image{64, 100, 1e-4, 1e-4, std::vector<std::uint8_t>(6400, 128)};
  ConfidenceMap map(p, 64, 100);
  std::vector<float> c;
  map.compute(image, c);
  for (int v = 0; v < 100; v += 7)
    for (int u = 0; u < 64; u += 9) CHECK(c[v * 64 + u] == Approx(1.0 - v / 99.0).margin(1e-4));
}

TEST_CASE("confidence matches a direct solve of the same graph") {
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(us(), phantom);
  const UsImage full = render(ustest::probeOnSurface(phantom, 0.036, 0.0, 0.0, 0.003), sim);
  // A 64 x 128 crop of the screw frame (speckle, the screw's echo, its shadow).
  UsImage image{64, 128, full.spacing_x_m, full.spacing_y_m, {}};
  for (int v = 0; v < 128; ++v)
    for (int u = 0; u < 64; ++u) image.pixels.push_back(full.at(u + 48, v * 4));
  board::UsConfidence p = us().confidence;
  p.downsample = 1;
  p.tolerance = 1e-9;
  p.max_iterations = 20000;
  ConfidenceMap map(p, 64, 128);
  std::vector<float> c;
  map.compute(image, c);
  const std::vector<double> reference = directConfidence(image, p);
  double worst = 0;
  for (std::size_t k = 0; k < c.size(); ++k) worst = std::max(worst, std::abs(c[k] - reference[k]));
  CHECK(worst < 1e-4);
}

TEST_CASE("confidence is near zero without contact and drops under a screw") {
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(us(), phantom);
  ConfidenceMap map(us().confidence, us().display.width, us().display.height);
  std::vector<float> c;
  const int w = us().display.width, h = us().display.height;
  const Eigen::Vector3d crown = geometry::BrainDome().levelCrown();

  SECTION("partial contact: the uncoupled lines") {
    const Eigen::Isometry3d pose =
        ustest::probeOnSurface(phantom, crown.x(), crown.y(), 0.0, 0.003, 0.2);
    map.compute(render(pose, sim), c);
    std::vector<double> coupling;
    sim.couplingFromPhantom(pose, coupling);
    std::vector<int> off, on;
    for (int u = 2; u < w - 2; ++u) {
      // Away from the contact edge by 3 lines, where the PSF mixes both.
      bool all_off = true, all_on = true;
      for (int k = -3; k <= 3; ++k) {
        const int i = std::clamp(u + k, 0, w - 1);
        all_off &= coupling[i] == 0.0;
        all_on &= coupling[i] == 1.0;
      }
      if (all_off) off.push_back(u);
      if (all_on) on.push_back(u);
    }
    REQUIRE(off.size() >= 10);
    REQUIRE(on.size() >= 40);
    // Below the lens reverberation (the first ~8 mm).
    const double off_mean = regionMean(c, w, off, h / 5, h);
    const double on_mean = regionMean(c, w, on, h / 5, h);
    INFO("uncoupled " << off_mean << " coupled " << on_mean);
    CHECK(off_mean < 0.05);
    CHECK(on_mean > 5 * off_mean);
  }

  SECTION("the shadow under a screw") {
    const Eigen::Isometry3d pose = ustest::probeOnSurface(phantom, 0.036, 0.0, 0.0, 0.003);
    map.compute(render(pose, sim), c);
    // Lines through the screw (ray intersection with the truth), and its far wall's depth.
    int screw = -1;
    for (int i = 0; i < phantom.inclusionCount(); ++i)
      if (phantom.inclusion(i).name == "screw_1") screw = i;
    REQUIRE(screw >= 0);
    std::vector<double> coupling;
    sim.couplingFromPhantom(pose, coupling);
    std::vector<int> shadow, beside;
    double far_wall = 0;
    for (int i = 0; i < sim.lines(); ++i) {
      const Eigen::Vector3d o = pose * Eigen::Vector3d(sim.lineX(i), 0, 0);
      double t0 = 0, t1 = 0;
      const bool hit = phantom.intersectInclusion(screw, o, pose.linear().col(2), t0, t1);
      if (hit && t1 - t0 > 0.003) {
        shadow.push_back(i);
        far_wall = std::max(far_wall, t1);
      } else if (!hit && coupling[i] == 1.0) {
        beside.push_back(i);
      }
    }
    REQUIRE(shadow.size() >= 5);
    REQUIRE(beside.size() >= 20);
    const int r0 = static_cast<int>(far_wall / (us().probe.depth_m / h)) + 10;
    const double in_shadow = regionMean(c, w, shadow, r0, h - 10);
    const double next_to = regionMean(c, w, beside, r0, h - 10);
    INFO("shadow " << in_shadow << " beside " << next_to);
    CHECK(in_shadow < 0.5 * next_to);
  }
}

TEST_CASE("the warm start saves iterations on the next frame") {
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(us(), phantom);
  ConfidenceMap map(us().confidence, us().display.width, us().display.height);
  std::vector<float> c;
  Eigen::Isometry3d pose = ustest::probeOnSurface(phantom, 0.004, -0.002, 0.0, 0.003);
  map.compute(render(pose, sim), c);
  const int cold = map.lastIterations();
  pose.translation() += 2e-4 * pose.linear().col(0);  // 0.2 mm later along the sweep
  map.compute(render(pose, sim), c);
  const int warm = map.lastIterations();
  INFO("cold " << cold << " warm " << warm);
  CHECK(warm < cold);
  CHECK(map.lastError() <= us().confidence.tolerance);
}

TEST_CASE("the scan-line measure with its two normalisations") {
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(us(), phantom);
  const UsImage coupled = render(ustest::probeOnSurface(phantom, 0.0, -0.047, 0.0, 0.003), sim);
  Eigen::Isometry3d lifted = ustest::probeOnSurface(phantom, 0.0, -0.047, 0.0, -0.005);
  const UsImage off = render(lifted, sim);
  ultrasound::ScanLineOptions mask;
  mask.first_row = 90;  // below the lens reverberation (~9 mm)
  const double ce_on =
      ultrasound::centralScanLineCrossEntropy(ultrasound::scanLineCrossEntropy(coupled, mask), 0.5);
  const double ce_off =
      ultrasound::centralScanLineCrossEntropy(ultrasound::scanLineCrossEntropy(off, mask), 0.5);
  CHECK(ce_on < 0.5);    // the paper's threshold: good contact
  CHECK(ce_off > 15.0);  // nearly all of -log(1e-9) = 20.7
  ultrasound::ScanLineOptions maximum = mask;
  maximum.normalisation = ultrasound::ScanLineNormalisation::kLineMaximum;
  const double ce_literal = ultrasound::centralScanLineCrossEntropy(
      ultrasound::scanLineCrossEntropy(coupled, maximum), 0.5);
  INFO("per-line maximum on good contact: " << ce_literal);
  CHECK(ce_literal > 0.5);  // taken literally it never reports good contact on speckle
}

}  // namespace
