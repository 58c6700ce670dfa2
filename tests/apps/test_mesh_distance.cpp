// The swap policy's distance of the probe to a candidate mesh (brute force) against the RT query
// on the same mesh (BVH, itself checked against brute force in test_surface).
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "apps/control/mesh_distance.hpp"
#include "control/surface/closest_point.hpp"
#include "control/surface/surface_model.hpp"
#include "geometry/brain_dome.hpp"

using namespace ius;

TEST_CASE("signed distance to a candidate mesh matches the surface query, inside and out") {
  geometry::BrainDomeParams params;
  params.rings = 24;
  const geometry::TriangleMesh mesh = geometry::BrainDome(params).mesh();
  const auto built = surface::buildSurfaceModel(mesh);
  REQUIRE(built.ok());
  surface::QueryScratch scratch;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> xy(-0.06, 0.06), z(0.0, 0.09);
  int inside = 0, outside = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p(xy(rng), xy(rng), z(rng));
    surface::SurfacePoint reference;
    REQUIRE(surface::closestPoint(*built.model, scratch, p, reference));
    const double d = apps::signedDistanceToMesh(mesh, p);
    CHECK(std::abs(std::abs(d) - std::abs(reference.signed_distance)) < 1e-12);
    if (reference.feature != surface::SurfaceFeature::kVertex) {
      CHECK((d < 0.0) == (reference.signed_distance < 0.0));
    }
    (d < 0.0 ? inside : outside) += 1;
  }
  CHECK(inside > 50);
  CHECK(outside > 50);
  CHECK(std::isnan(apps::signedDistanceToMesh(geometry::TriangleMesh{}, Eigen::Vector3d::Zero())));
}
