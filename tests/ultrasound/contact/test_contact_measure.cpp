// The measure image-guided contact decides on, on rendered frames of the sim board's dome at
// three places (the level crown, over grape_1, the flank at y = -47 mm) with the face from 3 mm
// above to 4 mm into the surface: the central echo fraction is near 0 without contact, reaches
// the board's threshold only with the central lines fully coupled, and stays below it at 70 %
// coupling or less. The mean central Karamalis confidence at the board's settings is printed
// beside it (it does not separate contact from no contact: see contact_measure.hpp).
#include <catch2/catch.hpp>

#include <cstdio>

#include "../us_test_support.hpp"
#include "ultrasound/bmode/bmode_simulator.hpp"
#include "ultrasound/confidence/confidence_map.hpp"
#include "ultrasound/contact/contact_measure.hpp"

using namespace ius;
using namespace ius::ultrasound;

TEST_CASE("The central echo fraction separates coupled from uncoupled images") {
  const board::Ultrasound& us = *ustest::simBoard().ultrasound;
  const Phantom phantom = Phantom::fromBoard(ustest::simBoard());
  BmodeSimulator sim(us, phantom);
  ConfidenceMap map(us.confidence, us.display.width, us.display.height);
  const double central = us.confidence.central_fraction;
  const double threshold = us.contact.confidence_threshold;
  const Eigen::Vector3d crown = geometry::BrainDome().levelCrown();
  int full = 0, partial = 0, none = 0;
  for (const Eigen::Vector2d& xy : {Eigen::Vector2d(crown.x(), crown.y()),
                                    Eigen::Vector2d(0.02, 0.018), Eigen::Vector2d(0.0, -0.047)}) {
    for (double press : {-0.003, -0.0008, -0.0004, 0.0, 0.0005, 0.001, 0.002, 0.004}) {
      const Eigen::Isometry3d pose = probeOnSurface(phantom, xy.x(), xy.y(), 0.0, press);
      std::vector<double> coupling;
      sim.couplingFromPhantom(pose, coupling);
      const int lo = static_cast<int>((0.5 - 0.5 * central) * sim.lines());
      const int hi = static_cast<int>((0.5 + 0.5 * central) * sim.lines());
      double coupled = 0.0;
      for (int i = lo; i < hi; ++i) coupled += coupling[i] / (hi - lo);
      UsImage image;
      sim.render(pose, coupling, image);
      const double echo = centralEchoFraction(image, central);
      std::vector<float> confidence;
      map.compute(image, confidence);
      const double mean_confidence =
          meanCentralConfidence(confidence, image.width, image.height, central);
      std::printf(
          "at (%.3f, %.3f) press %+.4f: central coupling %.2f echo fraction %.3f mean "
          "central confidence %.3f\n",
          xy.x(), xy.y(), press, coupled, echo, mean_confidence);
      INFO("press " << press << " coupling " << coupled << " echo fraction " << echo);
      if (coupled == 0.0) {
        CHECK(echo < 0.05);
        ++none;
      } else if (coupled <= 0.7) {
        CHECK(echo < threshold);
        ++partial;
      } else if (coupled == 1.0) {
        CHECK(echo >= threshold);
        ++full;
      }
    }
  }
  CHECK(none >= 3);
  CHECK(partial >= 3);
  CHECK(full >= 10);
}
