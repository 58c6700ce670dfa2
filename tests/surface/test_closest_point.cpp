#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <random>

#include "control/surface/closest_point.hpp"
#include "geometry/brain_dome.hpp"
#include "geometry/mesh_generators.hpp"
#include "geometry/mesh_perturbation.hpp"
#include "support/alloc_counter.hpp"

using namespace ius;
using Eigen::Vector3d;

namespace {

// Reference closest point on a triangle, independent of the Ericson code under test: the
// plane projection if it is inside, else the best of the three clamped edge projections.
Vector3d referenceClosest(const Vector3d& p, const Vector3d& a, const Vector3d& b,
                          const Vector3d& c) {
  const Vector3d n = (b - a).cross(c - a);
  const Vector3d q = p - n * (n.dot(p - a) / n.squaredNorm());
  const double l0 = n.dot((b - q).cross(c - q)), l1 = n.dot((c - q).cross(a - q)),
               l2 = n.dot((a - q).cross(b - q));
  if (l0 >= 0 && l1 >= 0 && l2 >= 0) return q;
  Vector3d best = a;
  const Vector3d v[3] = {a, b, c};
  for (int k = 0; k < 3; ++k) {
    const Vector3d e = v[(k + 1) % 3] - v[k];
    const double tau = std::clamp((p - v[k]).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const Vector3d x = v[k] + tau * e;
    if ((p - x).squaredNorm() < (p - best).squaredNorm()) best = x;
  }
  return best;
}

struct BruteForce {
  double distance;
  Vector3d point;
};

// Exhaustive search over all triangles with the reference above. To stay fast (also under
// ASan) a triangle is skipped only when its bounding sphere proves it cannot be closer.
class BruteForceMesh {
 public:
  explicit BruteForceMesh(const geometry::TriangleMesh& mesh) : mesh_(mesh) {
    for (const auto& t : mesh.triangles) {
      const Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
      const Vector3d& b = mesh.vertices[static_cast<std::size_t>(t[1])];
      const Vector3d& c = mesh.vertices[static_cast<std::size_t>(t[2])];
      const Vector3d centre = (a + b + c) / 3.0;
      centres_.push_back(centre);
      radii_.push_back(std::max({(a - centre).norm(), (b - centre).norm(), (c - centre).norm()}) *
                       (1 + 1e-12));
    }
  }
  // `hint` is any triangle; its distance is only an initial upper bound.
  BruteForce closest(const Vector3d& p, int hint) const {
    BruteForce best{std::numeric_limits<double>::infinity(), Vector3d::Zero()};
    const auto test = [&](std::size_t i) {
      const auto& t = mesh_.triangles[i];
      const Vector3d x = referenceClosest(p, mesh_.vertices[static_cast<std::size_t>(t[0])],
                                          mesh_.vertices[static_cast<std::size_t>(t[1])],
                                          mesh_.vertices[static_cast<std::size_t>(t[2])]);
      const double d = (p - x).norm();
      if (d < best.distance) best = {d, x};
    };
    if (hint >= 0) test(static_cast<std::size_t>(hint));
    for (std::size_t i = 0; i < mesh_.triangles.size(); ++i) {
      if ((p - centres_[i]).norm() - radii_[i] > best.distance) continue;
      test(i);
    }
    return best;
  }

 private:
  const geometry::TriangleMesh& mesh_;
  std::vector<Vector3d> centres_;
  std::vector<double> radii_;
};

BruteForce bruteForce(const geometry::TriangleMesh& mesh, const Vector3d& p) {
  return BruteForceMesh(mesh).closest(p, -1);
}

double uniform(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

Vector3d randomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  return Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
}

// Query points of every kind: near above/below, far, and close to edges and vertices.
Vector3d queryPoint(const surface::SurfaceModel& model, std::mt19937_64& rng, int kind) {
  const auto& mesh = model.mesh;
  const int t = static_cast<int>(rng() % mesh.triangles.size());
  const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
  const Vector3d a = mesh.vertices[static_cast<std::size_t>(tri[0])];
  const Vector3d b = mesh.vertices[static_cast<std::size_t>(tri[1])];
  const Vector3d c = mesh.vertices[static_cast<std::size_t>(tri[2])];
  const Vector3d& n = model.face_normals[static_cast<std::size_t>(t)];
  double u = uniform(rng, 0, 1), v = uniform(rng, 0, 1);
  if (u + v > 1) u = 1 - u, v = 1 - v;
  const Vector3d on = a + u * (b - a) + v * (c - a);
  switch (kind % 5) {
    case 0:  // near, above
      return on + n * uniform(rng, 0.0, 0.02);
    case 1:  // below the surface
      return on - n * uniform(rng, 0.0, 0.02);
    case 2:  // far away
      return on + randomUnit(rng) * uniform(rng, 0.1, 1.0);
    case 3: {  // near an edge
      const double tau = uniform(rng, 0, 1);
      return a + tau * (b - a) + randomUnit(rng) * std::pow(10.0, uniform(rng, -8, -2));
    }
    default:  // near a vertex
      return c + randomUnit(rng) * std::pow(10.0, uniform(rng, -8, -2));
  }
}

std::shared_ptr<const surface::SurfaceModel> build(const geometry::TriangleMesh& mesh) {
  auto result = surface::buildSurfaceModel(mesh);
  INFO(result.error);
  REQUIRE(result.ok());
  return result.model;
}

geometry::TriangleMesh testDome(int rings) {
  geometry::BrainDomeParams dome;
  dome.rings = rings;
  return geometry::makeBrainDome(dome);
}

}  // namespace

TEST_CASE("Ericson closest point on a triangle matches the reference and names the feature") {
  std::mt19937_64 rng(11);
  for (int i = 0; i < 20000; ++i) {
    const Vector3d a = Vector3d::Random(), b = Vector3d::Random(), c = Vector3d::Random();
    if ((b - a).cross(c - a).norm() < 1e-3) continue;
    const Vector3d p = 2 * Vector3d::Random();
    const auto hit = surface::closestPointOnTriangle(p, a, b, c);
    REQUIRE((hit.point - referenceClosest(p, a, b, c)).norm() < 1e-12);
    REQUIRE((hit.barycentric[0] * a + hit.barycentric[1] * b + hit.barycentric[2] * c - hit.point)
                .norm() < 1e-12);
    REQUIRE(hit.barycentric.sum() == Approx(1.0));
    const int zeros = (hit.barycentric.array() == 0.0).count();
    if (hit.feature == surface::SurfaceFeature::kVertex) REQUIRE(zeros == 2);
    if (hit.feature == surface::SurfaceFeature::kEdge) {
      REQUIRE(hit.barycentric[(hit.feature_index + 2) % 3] == 0.0);
    }
    if (hit.feature == surface::SurfaceFeature::kFace) REQUIRE(hit.barycentric.minCoeff() > 0.0);
  }
}

TEST_CASE("BVH query equals brute force within 1e-9 m on 100,000 queries") {
  geometry::PlaneParams plane;
  plane.divisions_x = plane.divisions_y = 20;
  geometry::SphereCapParams cap;
  cap.rings = 14;
  geometry::HoleParams holes;
  holes.radius = 0.01;
  const std::vector<geometry::TriangleMesh> meshes = {
      geometry::makePlane(plane), geometry::makeSphereCap(cap), testDome(16),
      geometry::punchHoles(geometry::addNoise(testDome(14), 0.0003, 3), holes)};
  std::mt19937_64 rng(42);
  int queries = 0;
  for (const auto& mesh : meshes) {
    const auto model = build(mesh);
    const BruteForceMesh brute(model->mesh);
    surface::QueryScratch warm;  // consecutive queries: exercises the warm start
    for (int i = 0; i < 25000; ++i) {
      const Vector3d p = queryPoint(*model, rng, i);
      surface::QueryScratch cold;
      surface::SurfacePoint out;
      REQUIRE(surface::closestPoint(*model, (i % 2) ? warm : cold, p, out));
      const BruteForce reference = brute.closest(p, out.triangle);
      const double distance = (p - out.point).norm();
      INFO("query " << i << " p " << p.transpose());
      REQUIRE(std::abs(distance - reference.distance) <= 1e-9);
      REQUIRE(std::abs(std::abs(out.signed_distance) - reference.distance) <= 1e-9);
      // The point itself, unless two distinct points are equally close (medial axis).
      if ((out.point - reference.point).norm() > 1e-9) {
        REQUIRE(std::abs(distance - reference.distance) <= 1e-12);
      }
      ++queries;
    }
  }
  CHECK(queries >= 100000);
}

TEST_CASE("frontier reuse along a coherent path equals brute force within 1e-9 m") {
  // The RT loop moves p by micrometres per cycle; the query then re-examines only the frontier
  // entries whose Lipschitz-decayed bound fell below the best distance. A random walk with
  // steps from 0.1 um to 0.3 mm at heights from 2 cm above to 5 mm below the surface, with an
  // occasional jump, over the noisy dome with holes (boundary edges and vertices).
  geometry::HoleParams holes;
  holes.radius = 0.01;
  const auto model =
      build(geometry::punchHoles(geometry::addNoise(testDome(16), 0.0003, 5), holes));
  const BruteForceMesh brute(model->mesh);
  std::mt19937_64 rng(77);
  surface::QueryScratch scratch;
  surface::SurfacePoint out;
  Vector3d p(0.0, 0.0, 0.08);
  const int queries = 20000;
  for (int i = 0; i < queries; ++i) {
    if (i % 2000 == 0) {
      p = queryPoint(*model, rng, i / 2000);  // a jump
    } else {
      p += randomUnit(rng) * std::pow(10.0, uniform(rng, -7, -3.5));
      if (i % 500 == 0) p.z() += uniform(rng, -0.005, 0.005);
    }
    REQUIRE(surface::closestPoint(*model, scratch, p, out));
    const BruteForce reference = brute.closest(p, out.triangle);
    const double distance = (p - out.point).norm();
    INFO("query " << i << " p " << p.transpose());
    REQUIRE(std::abs(distance - reference.distance) <= 1e-9);
    if ((out.point - reference.point).norm() > 1e-9) {
      REQUIRE(std::abs(distance - reference.distance) <= 1e-12);
    }
  }
  // The frontier was reused: most queries did not search afresh.
  CHECK(scratch.frontier_rebuilds < queries / 4);
}

TEST_CASE("warm start from another model is ignored") {
  const auto a = build(testDome(10));
  const auto b = build(geometry::makePlane());
  surface::QueryScratch scratch;
  surface::SurfacePoint out;
  const Vector3d p(0.01, 0.02, 0.07);
  REQUIRE(surface::closestPoint(*a, scratch, p, out));
  REQUIRE(surface::closestPoint(*b, scratch, p, out));
  CHECK((p - out.point).norm() == Approx(bruteForce(b->mesh, p).distance).margin(1e-12));
}

TEST_CASE("sign of d: outside positive, inside negative") {
  SECTION("sphere cap: sign of |p| - R") {
    geometry::SphereCapParams cap;
    cap.radius = 0.1;
    cap.cap_angle = 1.0;
    cap.rings = 16;
    const auto model = build(geometry::makeSphereCap(cap));
    std::mt19937_64 rng(5);
    surface::QueryScratch scratch;
    for (int i = 0; i < 5000; ++i) {
      const double polar = 0.8 * std::acos(uniform(rng, std::cos(1.0), 1.0));
      const double azimuth = uniform(rng, 0, 2 * M_PI);
      const double offset = (i % 2 ? 1 : -1) * std::pow(10.0, uniform(rng, -5, -1.5));
      const Vector3d dir(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth),
                         std::cos(polar));
      // The mesh lies inside the sphere by at most the chord sagitta; measure from the mesh.
      surface::SurfacePoint on;
      REQUIRE(surface::closestPoint(*model, scratch, 0.1 * dir, on));
      const Vector3d p = on.point + offset * dir;
      surface::SurfacePoint out;
      REQUIRE(surface::closestPoint(*model, scratch, p, out));
      REQUIRE((out.signed_distance > 0) == (offset > 0));
    }
  }
  SECTION("brain dome: above versus below the mesh") {
    const auto model = build(testDome(16));
    std::mt19937_64 rng(6);
    surface::QueryScratch scratch;
    int checked = 0;
    for (int i = 0; i < 5000; ++i) {
      // A point on the mesh, moved off it along the face normal by less than the folds' radii.
      const int t = static_cast<int>(rng() % model->mesh.triangles.size());
      const auto& tri = model->mesh.triangles[static_cast<std::size_t>(t)];
      const Vector3d on = (model->mesh.vertices[static_cast<std::size_t>(tri[0])] +
                           model->mesh.vertices[static_cast<std::size_t>(tri[1])] +
                           model->mesh.vertices[static_cast<std::size_t>(tri[2])]) /
                          3.0;
      const double offset = (i % 2 ? 1 : -1) * std::pow(10.0, uniform(rng, -7, -4));
      surface::SurfacePoint out;
      REQUIRE(surface::closestPoint(*model, scratch, on + offset * model->face_normals[t], out));
      REQUIRE((out.signed_distance > 0) == (offset > 0));
      REQUIRE(std::abs(out.signed_distance) == Approx(std::abs(offset)).epsilon(1e-6));
      ++checked;
    }
    CHECK(checked == 5000);
  }
}

namespace {
// Central finite differences of the query outputs, kept only if p +- h stay on one feature.
struct Numeric {
  Eigen::Matrix<double, 2, 3> ds;
  Vector3d dd;
  Eigen::Matrix3d dnormal, dtangent;
};

bool numericDerivatives(const surface::SurfaceModel& model, const Vector3d& p,
                        const surface::SurfacePoint& at, double h, Numeric& numeric) {
  surface::QueryScratch scratch;
  for (int k = 0; k < 3; ++k) {
    surface::SurfacePoint plus, minus;
    const Vector3d step = h * Vector3d::Unit(k);
    surface::closestPoint(model, scratch, p + step, plus);
    surface::closestPoint(model, scratch, p - step, minus);
    for (const auto* q : {&plus, &minus}) {
      if (q->triangle != at.triangle || q->feature != at.feature ||
          q->feature_index != at.feature_index) {
        return false;
      }
    }
    numeric.ds.col(k) = (plus.s - minus.s) / (2 * h);
    numeric.dd[k] = (plus.signed_distance - minus.signed_distance) / (2 * h);
    numeric.dnormal.col(k) = (plus.normal - minus.normal) / (2 * h);
    numeric.dtangent.col(k) = (plus.frame.col(0) - minus.frame.col(0)) / (2 * h);
  }
  return true;
}
}  // namespace

TEST_CASE("derivatives with respect to p match finite differences on faces, edges, vertices") {
  const auto model = build(testDome(16));
  std::mt19937_64 rng(8);
  surface::QueryScratch scratch;
  int checked[3] = {0, 0, 0};
  for (int i = 0; i < 20000; ++i) {
    Vector3d p = queryPoint(*model, rng, i % 2 == 0 ? 0 : 1);
    if (i % 4 == 3) p += randomUnit(rng) * 0.003;
    if (i % 8 == 5) {  // off a vertex: vertex regions
      // Along the vertex normal, whose cone is the vertex region at convex (above) or concave
      // (below) vertices.
      const std::size_t v = rng() % model->mesh.vertices.size();
      const Vector3d direction = (model->vertex_normals[v] + 0.1 * randomUnit(rng)).normalized();
      p = model->mesh.vertices[v] + ((i / 8) % 2 ? 0.002 : -0.002) * direction;
    }
    surface::SurfacePoint out;
    REQUIRE(surface::closestPoint(*model, scratch, p, out));
    if (std::abs(out.signed_distance) < 1e-4) continue;  // keep d's gradient well defined
    Numeric numeric;
    if (!numericDerivatives(*model, p, out, 1e-7, numeric)) continue;
    const int feature = static_cast<int>(out.feature);
    ++checked[feature];
    INFO("feature " << feature << " p " << p.transpose());
    // d is exact everywhere. The interpolated fields' derivatives are exact inside a face; on
    // edges and vertices they are blended from the adjacent faces (see the next test), so
    // there they are checked against the faces, not against the finite differences.
    REQUIRE((out.dd_dp - numeric.dd).norm() < 1e-6);
    if (out.feature != surface::SurfaceFeature::kFace) continue;
    // Normal and tangent derivatives scale with 1/edge length (~5 mm): ~200 per metre.
    REQUIRE((out.ds_dp - numeric.ds).norm() < 1e-6);
    REQUIRE((out.dnormal_dp - numeric.dnormal).norm() < 1e-5 * (1 + out.dnormal_dp.norm()));
    REQUIRE((out.dtangent1_dp - numeric.dtangent).norm() < 1e-5 * (1 + out.dtangent1_dp.norm()));
  }
  CHECK(checked[0] > 1000);
  CHECK(checked[1] > 100);
  CHECK(checked[2] > 30);
}

TEST_CASE(
    "derivatives stay continuous where the closest point moves between faces, edges and "
    "vertices") {
  // A probe path over the folded dome at 10 um steps, above and inside the surface. Where the
  // closest point leaves a face for an edge or vertex, the exact derivative of the closest-point
  // map loses its across-feature part (ds/dp drops from ~rank 2 to rank 1 or 0); the blended
  // derivatives must change only as much as the neighbouring faces' derivatives differ.
  const auto model = build(testDome(16));
  surface::QueryScratch scratch;
  int features_seen[3] = {0, 0, 0};
  double largest_ds_step = 0.0, largest_normal_step = 0.0;
  for (const double height : {0.003, -0.002}) {
    surface::SurfacePoint previous;
    bool have_previous = false;
    for (double x = -0.02; x <= 0.02; x += 1e-5) {
      const Vector3d above(x, 0.003, 0.0);
      surface::SurfacePoint on;
      REQUIRE(surface::closestPoint(*model, scratch, above + Vector3d(0, 0, 1.0), on));
      surface::SurfacePoint out;
      REQUIRE(surface::closestPoint(*model, scratch, on.point + height * on.normal, out));
      ++features_seen[static_cast<int>(out.feature)];
      if (have_previous) {
        largest_ds_step = std::max(largest_ds_step, (out.ds_dp - previous.ds_dp).norm());
        largest_normal_step =
            std::max(largest_normal_step, (out.dnormal_dp - previous.dnormal_dp).norm());
      }
      previous = out;
      have_previous = true;
    }
  }
  INFO("faces " << features_seen[0] << ", edges " << features_seen[1] << ", vertices "
                << features_seen[2]);
  CHECK(features_seen[1] > 50);  // the path does cross edge regions
  // ds/dp is ~1 (metres of s per metre of p, rank 2): the exact derivative drops to rank 1 on an
  // edge and to 0 at a vertex, a step of ~1.4. Blending leaves the vertex-to-edge transitions.
  CHECK(largest_ds_step < 0.6);
  INFO("largest one-step change of dnormal/dp " << largest_normal_step << " 1/m");
}

TEST_CASE("frame outputs are consistent") {
  const auto model = build(testDome(16));
  std::mt19937_64 rng(9);
  surface::QueryScratch scratch;
  for (int i = 0; i < 2000; ++i) {
    surface::SurfacePoint out;
    REQUIRE(surface::closestPoint(*model, scratch, queryPoint(*model, rng, i), out));
    REQUIRE((out.frame.transpose() * out.frame - Eigen::Matrix3d::Identity()).norm() < 1e-12);
    REQUIRE(out.frame.determinant() == Approx(1.0));
    REQUIRE((out.frame.col(2) - out.normal).norm() < 1e-15);
    // Derivatives of unit vectors are orthogonal to them.
    REQUIRE((out.normal.transpose() * out.dnormal_dp).norm() < 1e-9 * (1 + out.dnormal_dp.norm()));
    REQUIRE((out.frame.col(0).transpose() * out.dtangent1_dp).norm() <
            1e-9 * (1 + out.dtangent1_dp.norm()));
  }
}

TEST_CASE("normal, frame and s are continuous across edges") {
  // The probe crosses from one face to its neighbour: two surface points 1e-7 m either side of
  // a shared edge. Face normals jump there; the query's normal, frame and s must not.
  const auto model = build(testDome(16));
  const auto& mesh = model->mesh;
  std::vector<std::vector<int>> faces_of_edge(model->edge_normals.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) {
      faces_of_edge[static_cast<std::size_t>(model->triangle_edges[t][k])].push_back(
          static_cast<int>(t));
    }
  }
  const auto centroidOf = [&](int t) {
    const auto& tri = mesh.triangles[static_cast<std::size_t>(t)];
    return Vector3d((mesh.vertices[static_cast<std::size_t>(tri[0])] +
                     mesh.vertices[static_cast<std::size_t>(tri[1])] +
                     mesh.vertices[static_cast<std::size_t>(tri[2])]) /
                    3.0);
  };
  std::mt19937_64 rng(10);
  surface::QueryScratch scratch;
  int straddles = 0;
  double largest_face_jump = 0.0;
  for (std::size_t t = 0; t < mesh.triangles.size(); t += 2) {
    const int edge = model->triangle_edges[t][0];
    const auto& faces = faces_of_edge[static_cast<std::size_t>(edge)];
    if (faces.size() != 2) continue;  // boundary edge
    const auto& tri = mesh.triangles[t];
    const Vector3d a = mesh.vertices[static_cast<std::size_t>(tri[0])];
    const Vector3d b = mesh.vertices[static_cast<std::size_t>(tri[1])];
    const Vector3d mid = a + uniform(rng, 0.2, 0.8) * (b - a);
    const Vector3d into_first = (centroidOf(faces[0]) - mid).normalized();
    const Vector3d into_second = (centroidOf(faces[1]) - mid).normalized();
    surface::SurfacePoint first, second;
    REQUIRE(surface::closestPoint(*model, scratch, mid + 1e-7 * into_first, first));
    REQUIRE(surface::closestPoint(*model, scratch, mid + 1e-7 * into_second, second));
    REQUIRE(first.triangle == faces[0]);
    REQUIRE(second.triangle == faces[1]);
    ++straddles;
    largest_face_jump =
        std::max(largest_face_jump, (model->face_normals[static_cast<std::size_t>(faces[0])] -
                                     model->face_normals[static_cast<std::size_t>(faces[1])])
                                        .norm());
    REQUIRE((first.normal - second.normal).norm() < 1e-4);
    REQUIRE((first.frame - second.frame).norm() < 1e-4);
    REQUIRE((first.s - second.s).norm() < 3e-7);
  }
  CHECK(straddles >= 500);
  CHECK(largest_face_jump > 0.1);  // the faces themselves do jump
}

TEST_CASE("closest-point query allocates nothing and rejects non-finite points") {
  const auto model = build(testDome(16));
  surface::QueryScratch scratch;
  std::vector<Vector3d> points;
  std::mt19937_64 rng(12);
  for (int i = 0; i < 1000; ++i) points.push_back(queryPoint(*model, rng, i));
  surface::SurfacePoint out;
  double sum = 0.0;
  const std::size_t allocations = testing::countAllocations([&] {
    for (const auto& p : points) {
      surface::closestPoint(*model, scratch, p, out);
      sum += out.signed_distance;
    }
  });
  CHECK(allocations == 0);
  CHECK(std::isfinite(sum));
  CHECK_FALSE(surface::closestPoint(*model, scratch,
                                    Vector3d(std::numeric_limits<double>::quiet_NaN(), 0, 0), out));
  CHECK_FALSE(out.valid);
}
