// The phantom described once (boards/sim/phantom.yaml through the board loader) and its ground
// truth: the board's ultrasound section, point queries against the analytic shapes, masks
// against the analytic volumes, ray intersections against brute-force marching, and the errors
// a bad probe or phantom description gives (naming the file, the field and the value).
#include <cmath>
#include <map>

#include <catch2/catch.hpp>

#include "board/board_error.hpp"
#include "us_test_support.hpp"

namespace {

using namespace ius;
using Catch::Matchers::Contains;
using ustest::simBoard;

TEST_CASE("sim board ultrasound section and phantom file load") {
  const board::Board& board = simBoard();
  REQUIRE(board.ultrasound);
  const board::Ultrasound& us = *board.ultrasound;
  CHECK(us.source == "sim");
  CHECK(us.probe.aperture_m == Approx(0.038));
  CHECK(us.probe.lines >= 128);
  CHECK(us.probe.depth_m >= 0.04);
  CHECK(us.probe.depth_m <= 0.06);
  CHECK(us.probe.centre_frequency_hz == Approx(10e6));
  CHECK(us.display.width == 128);
  CHECK(us.display.height == 512);
  // The board's calibration is the nominal one: line 0 at the face, image y into the tissue.
  const Eigen::Matrix3d r = board::rotationFromRpy(us.probe.probe_T_image.rpy);
  CHECK((r.col(0) - Eigen::Vector3d::UnitX()).norm() < 1e-6);
  CHECK((r.col(1) - Eigen::Vector3d::UnitZ()).norm() < 1e-6);
  const double sx = us.probe.aperture_m / us.display.width;
  CHECK(us.probe.probe_T_image.xyz.x() == Approx(-0.5 * (us.display.width - 1) * sx).epsilon(1e-4));
  REQUIRE(us.phantom_file == ustest::fs::path(IUS_BOARDS_DIR) / "sim/phantom.yaml");
  const board::UsPhantom phantom = board::loadUsPhantom(us.phantom_file);
  std::map<std::string, int> kinds;
  for (const auto& inc : phantom.inclusions) ++kinds[inc.kind];
  CHECK(kinds["olive"] >= 1);
  CHECK(kinds["grape"] >= 1);
  CHECK(kinds["blueberry"] >= 1);
  CHECK(kinds["screw"] >= 1);
  CHECK(phantom.materials[phantom.body_material].name == "gelatine");
}

TEST_CASE("phantom point queries match the analytic shapes") {
  const ultrasound::Phantom phantom = ultrasound::Phantom::fromBoard(simBoard());
  for (int i = 0; i < phantom.inclusionCount(); ++i) {
    const Eigen::Isometry3d& pose = phantom.phantomTInclusion(i);
    const auto& inc = phantom.inclusion(i);
    INFO(inc.name);
    CHECK(phantom.inclusionAt(pose.translation()) == i);
    CHECK(phantom.regionAt(pose.translation()) == i);
    // Just inside and just outside along each local axis.
    for (int axis = 0; axis < 3; ++axis) {
      double extent = inc.shape == board::UsShape::kEllipsoid ? inc.semi_axes_m[axis]
                      : axis < 2                              ? inc.radius_m
                                                              : 0.5 * inc.length_m;
      const Eigen::Vector3d dir = pose.linear().col(axis);
      CHECK(phantom.inclusionAt(pose.translation() + 0.98 * extent * dir) == i);
      CHECK(phantom.regionAt(pose.translation() + 1.02 * extent * dir) ==
            ultrasound::Phantom::kBody);
    }
    CHECK(phantom.material(i)->name ==
          board::loadUsPhantom(simBoard().ultrasound->phantom_file).materials[inc.material].name);
  }
  CHECK(phantom.regionAt(Eigen::Vector3d(0, 0, 0.07)) == ultrasound::Phantom::kOutside);
  CHECK(phantom.regionAt(Eigen::Vector3d(0, 0, -0.001)) == ultrasound::Phantom::kSupport);
  CHECK(phantom.regionAt(Eigen::Vector3d(0.05, 0.03, 0.01)) == ultrasound::Phantom::kBody);
  CHECK(phantom.material(ultrasound::Phantom::kOutside) == nullptr);
  // The top is the brain dome's surface (the plant's contact surface).
  const geometry::BrainDome dome;
  CHECK(phantom.surfaceHeight(0.01, -0.02) == Approx(dome.height(0.01, -0.02)));
  // The base pose is the simulator's work cell (sim::defaultBaseTPhantom: (0.5, 0, 0)).
  CHECK((phantom.baseTPhantom().translation() - Eigen::Vector3d(0.5, 0, 0)).norm() < 1e-12);
}

TEST_CASE("inclusion masks hold the analytic volume and the centroid") {
  const ultrasound::Phantom phantom = ultrasound::Phantom::fromBoard(simBoard());
  for (int i = 0; i < phantom.inclusionCount(); ++i) {
    INFO(phantom.inclusion(i).name);
    const Eigen::AlignedBox3d box = phantom.inclusionBounds(i);
    ultrasound::VoxelGrid grid;
    grid.spacing_m = 2.0e-4;
    const Eigen::Vector3d origin = box.min() - Eigen::Vector3d::Constant(1e-3);
    grid.phantom_T_grid = Eigen::Translation3d(origin) * Eigen::AngleAxisd::Identity();
    grid.size = ((box.sizes().array() + 2e-3) / grid.spacing_m).ceil().cast<int>();
    const std::vector<std::uint8_t> mask = ultrasound::inclusionMask(phantom, i, grid);
    double count = 0;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    bool touches_border = false;
    std::size_t n = 0;
    for (int z = 0; z < grid.size.z(); ++z) {
      for (int y = 0; y < grid.size.y(); ++y) {
        for (int x = 0; x < grid.size.x(); ++x, ++n) {
          if (!mask[n]) continue;
          count += 1;
          sum += origin + Eigen::Vector3d(x, y, z) * grid.spacing_m;
          if (x == 0 || y == 0 || z == 0 || x + 1 == grid.size.x() || y + 1 == grid.size.y() ||
              z + 1 == grid.size.z())
            touches_border = true;
        }
      }
    }
    CHECK_FALSE(touches_border);  // the tight box holds the whole shape
    const double volume = count * std::pow(grid.spacing_m, 3);
    CHECK(volume == Approx(phantom.inclusionVolume(i)).epsilon(0.03));
    CHECK((sum / count - phantom.inclusionCentroid(i)).norm() < 1.5e-4);  // under one voxel
  }
}

TEST_CASE("ray intersections match brute-force marching") {
  const ultrasound::Phantom phantom = ultrasound::Phantom::fromBoard(simBoard());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  int hits = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const int i = trial % phantom.inclusionCount();
    const Eigen::Vector3d centre = phantom.inclusionCentroid(i);
    const Eigen::Vector3d o = centre + 0.02 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const Eigen::Vector3d target =
        centre + 0.006 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const Eigen::Vector3d d = (target - o).normalized();
    double t0 = 0, t1 = 0;
    const bool hit = phantom.intersectInclusion(i, o, d, t0, t1);
    double first = -1, last = -1;
    for (double t = 0; t < 0.06; t += 1e-5) {
      if (phantom.insideInclusion(i, o + t * d)) {
        if (first < 0) first = t;
        last = t;
      }
    }
    INFO(phantom.inclusion(i).name << " trial " << trial);
    REQUIRE(hit == (first >= 0));
    if (hit && t0 > 0) {
      ++hits;
      CHECK(std::abs(t0 - first) < 2e-5);
      CHECK(std::abs(t1 - last) < 2e-5);
      const Eigen::Vector3d p = o + t0 * d;
      const Eigen::Vector3d n = phantom.inclusionNormal(i, p);
      CHECK_FALSE(phantom.insideInclusion(i, p + 1e-4 * n));  // points outward
      CHECK(phantom.insideInclusion(i, p - 1e-4 * n));
    }
  }
  CHECK(hits > 200);
}

TEST_CASE("bad ultrasound sections and phantom files name the field") {
  const std::string board_yaml =
      ustest::readText(ustest::fs::path(IUS_BOARDS_DIR) / "sim/board.yaml");
  const std::string phantom_yaml =
      ustest::readText(ustest::fs::path(IUS_BOARDS_DIR) / "sim/phantom.yaml");
  auto loadError = [&](const std::string& tag, const std::string& b, const std::string& p) {
    const auto dir = ustest::boardVariant(tag, b, p);
    std::string message;
    try {
      const board::Board board = board::loadBoard(dir);
      ultrasound::Phantom::fromBoard(board);
    } catch (const std::exception& error) {
      message = error.what();
    }
    ustest::fs::remove_all(dir);
    return message;
  };
  SECTION("a calibration that turns the image") {
    const std::string m = loadError(
        "calib", ustest::patched(board_yaml, "rpy: [1.5707963, 0, 0]}", "rpy: [1.2, 0, 0]}"),
        phantom_yaml);
    CHECK_THAT(m, Contains("ultrasound.probe.image_to_probe.rpy"));
    CHECK_THAT(m, Contains("within 5 deg"));
  }
  SECTION("fewer lines than the simulator's minimum") {
    const std::string m =
        loadError("lines", ustest::patched(board_yaml, "lines: 128", "lines: 8"), phantom_yaml);
    CHECK_THAT(m, Contains("ultrasound.probe.lines = '8'"));
  }
  SECTION("a contact force above the board's limit") {
    const std::string m =
        loadError("force", ustest::patched(board_yaml, "force_max_n: 2.0}", "force_max_n: 3.5}"),
                  phantom_yaml);
    CHECK_THAT(m, Contains("ultrasound.contact.force_max_n = '3.5'"));
  }
  SECTION("an unknown material") {
    const std::string m = loadError("material", board_yaml,
                                    ustest::patched(phantom_yaml, "kind: grape, material: grape",
                                                    "kind: grape, material: raisin"));
    CHECK_THAT(m, Contains("phantom.yaml"));
    CHECK_THAT(m, Contains("inclusions[2].material = 'raisin'"));
  }
  SECTION("overlapping inclusions") {
    const std::string m =
        loadError("overlap", board_yaml,
                  ustest::patched(phantom_yaml, "centre_m: [0.004, -0.002, 0.046]",
                                  "centre_m: [0.01, -0.01, 0.038]"));
    CHECK_THAT(m, Contains("inclusions[4].centre_m"));
    CHECK_THAT(m, Contains("1 mm clear of 'olive_2'"));
  }
  SECTION("an inclusion through the folded surface") {
    const std::string m =
        loadError("cover", board_yaml,
                  ustest::patched(phantom_yaml, "centre_m: [0.004, -0.002, 0.046]",
                                  "centre_m: [0.05, 0.0, 0.048]"));
    CHECK_THAT(m, Contains("phantom.yaml: inclusions[4] (blueberry_1).centre_m"));
    CHECK_THAT(m, Contains("of tissue around the inclusion"));
  }
}

}  // namespace
