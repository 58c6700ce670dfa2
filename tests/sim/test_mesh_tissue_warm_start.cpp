// MeshTissue's answer is a function of the point alone, bit for bit, whatever the query's warm
// start: the per-sample warm start (a speed change of ius-sim, issue 13 item 5) gives the same
// contact as one scratch shared by all samples (as before it) and as cold queries. The probe face
// descends onto the dome's crown, presses 6 mm in, slides 20 mm while turning and lifts off again,
// in plant-step increments (10 um); at every step each sample's signed distance and normal, and the
// face's force and moment, are compared with ==.
#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include "control/surface/surface_model.hpp"
#include "sim/bus_sim/phantom_scene.hpp"
#include "sim/plant/mesh_tissue.hpp"
#include "sim/plant/winkler_contact.hpp"
#include "sim_test_board.hpp"

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Answers every sample through MeshTissue::signedDistance: one scratch for all samples, as
// MeshTissue did before it kept one per sample; or (cold) a new MeshTissue for every query.
class SharedScratchTissue final : public ius::sim::TissueSurface {
 public:
  SharedScratchTissue(std::shared_ptr<const ius::surface::SurfaceModel> model, bool cold)
      : model_(model), cold_(cold), shared_(std::move(model)) {}
  bool signedDistance(const Vector3d& p, double& distance, Vector3d& normal) override {
    if (!cold_) return shared_.signedDistance(p, distance, normal);
    ius::sim::MeshTissue fresh(model_);
    return fresh.signedDistance(p, distance, normal);
  }

 private:
  std::shared_ptr<const ius::surface::SurfaceModel> model_;
  bool cold_;
  ius::sim::MeshTissue shared_;
};

}  // namespace

TEST_CASE("MeshTissue per-sample warm start: contact bit-identical to shared and cold queries",
          "[sim][contact]") {
  const ius::sim::PhantomScene scene = ius::sim::makeDomeScene(ius::sim::defaultBaseTPhantom());
  ius::surface::SurfaceBuildParams build;
  build.chart.origin = scene.crown;
  build.chart.s1_direction = Vector3d::UnitX();
  build.chart.focus_radius = 0.04;
  const auto built = ius::surface::buildSurfaceModel(scene.mesh, build);
  INFO(built.error);
  REQUIRE(built.ok());
  ius::sim::MeshTissue per_sample(built.model);
  SharedScratchTissue shared(built.model, false);
  SharedScratchTissue cold(built.model, true);
  const ius::sim::WinklerContact contact(ius::sim::testing::simBoard().plant->tissue);

  const Matrix3d face_down = Eigen::AngleAxisd(M_PI, Vector3d::UnitX()).toRotationMatrix();
  const Vector3d v(0.01, 0.0, -0.005), w(0.0, 0.0, 0.2);
  int steps_in_contact = 0, samples_compared = 0;
  const int steps = 4000;
  for (int k = 0; k <= steps; ++k) {
    // 0..1000: down from 3 mm above to 6 mm in; 1000..3000: slide 20 mm, turn 0.2 rad;
    // 3000..4000: up to 3 mm above.
    const double s = static_cast<double>(k);
    const double depth = k < 1000 ? -0.003 + 0.009 * s / 1000.0
                                  : (k < 3000 ? 0.006 : 0.006 - 0.009 * (s - 3000.0) / 1000.0);
    const double slide = 0.02 * std::clamp((s - 1000.0) / 2000.0, 0.0, 1.0);
    const Matrix3d rotation =
        Eigen::AngleAxisd(10.0 * slide, Vector3d::UnitZ()).toRotationMatrix() * face_down;
    const Vector3d origin = scene.crown + Vector3d(slide, 0.3 * slide, -depth);
    const auto a = contact.compute(per_sample, rotation, origin, v, w);
    const auto b = contact.compute(shared, rotation, origin, v, w);
    const auto c = contact.compute(cold, rotation, origin, v, w);
    REQUIRE(a.force == b.force);
    REQUIRE(a.force == c.force);
    REQUIRE(a.moment == b.moment);
    REQUIRE(a.moment == c.moment);
    REQUIRE(a.samples_in_contact == c.samples_in_contact);
    REQUIRE(a.max_depth_m == c.max_depth_m);
    steps_in_contact += a.samples_in_contact > 0;
    // Points on the face through the per-sample entry point (samples of their own) against cold.
    if (k % 50 == 0) {
      for (int i = 0; i < contact.sampleCount(); ++i) {
        const Vector3d p =
            origin + rotation * Vector3d(0.001 * (i % 20) - 0.0095, 0.002 * (i / 20) - 0.005, 0.0);
        double d1 = 0.0, d2 = 0.0;
        Vector3d n1, n2;
        const bool ok1 = per_sample.sampleSignedDistance(1000 + i, p, d1, n1);
        const bool ok2 = cold.signedDistance(p, d2, n2);
        REQUIRE(ok1 == ok2);
        REQUIRE(d1 == d2);
        REQUIRE(n1 == n2);
        ++samples_compared;
      }
    }
  }
  CHECK(steps_in_contact > 2000);  // the comparison covered contact, not only free space
  CHECK(samples_compared > 5000);
}
