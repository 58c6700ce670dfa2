// The orientation field (orientation_field.hpp): the normals that set the probe orientation,
// smoothed over the probe footprint, while the distance keeps the exact mesh.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include "control/surface/closest_point.hpp"
#include "control/surface/surface_model.hpp"
#include "geometry/brain_dome.hpp"
#include "geometry/mesh_generators.hpp"
#include "geometry/mesh_perturbation.hpp"

using namespace ius;
using Eigen::Vector3d;

namespace {

std::shared_ptr<const surface::SurfaceModel> build(const geometry::TriangleMesh& mesh, double sigma,
                                                   const Vector3d& origin) {
  surface::SurfaceBuildParams params;
  params.chart.origin = origin;
  params.chart.focus_radius = 0.04;
  params.orientation_smoothing_m = sigma;
  const auto result = surface::buildSurfaceModel(mesh, params);
  INFO(result.error);
  REQUIRE(result.ok());
  return result.model;
}

double angle(const Vector3d& a, const Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// The largest turn of the orientation normal per metre along an edge, over the edges whose
// both ends are within `radius` of `centre` (horizontally).
double maxNormalTurnRate(const surface::SurfaceModel& model, const Vector3d& centre,
                         double radius) {
  double rate = 0.0;
  for (const Eigen::Vector3i& tri : model.mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::size_t>(tri[k]);
      const auto b = static_cast<std::size_t>(tri[(k + 1) % 3]);
      const Vector3d& pa = model.mesh.vertices[a];
      const Vector3d& pb = model.mesh.vertices[b];
      if ((pa - centre).head<2>().norm() > radius || (pb - centre).head<2>().norm() > radius)
        continue;
      rate = std::max(rate, angle(model.orientation_normals[a], model.orientation_normals[b]) /
                                (pa - pb).norm());
    }
  }
  return rate;
}

}  // namespace

TEST_CASE(
    "orientation field: sigma 0 keeps the angle-weighted normals, a negative one is refused") {
  const auto mesh = geometry::makeSphereCap({0.08, 0.9, 16});
  const auto model = build(mesh, 0.0, Vector3d(0, 0, 0.08));
  REQUIRE(model->orientation_normals.size() == model->vertex_normals.size());
  for (std::size_t i = 0; i < model->vertex_normals.size(); ++i) {
    CHECK((model->orientation_normals[i] - model->vertex_normals[i]).norm() == 0.0);
  }
  surface::SurfaceBuildParams params;
  params.orientation_smoothing_m = -0.001;
  const auto refused = surface::buildSurfaceModel(mesh, params);
  CHECK_FALSE(refused.ok());
  CHECK(refused.error.find("orientation_smoothing_m") != std::string::npos);
}

TEST_CASE("orientation field: on a sphere the smoothed normals stay radial") {
  const auto mesh = geometry::makeSphereCap({0.08, 0.9, 32});
  const auto model = build(mesh, 0.006, Vector3d(0, 0, 0.08));
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    REQUIRE(model->orientation_normals[i].norm() == Approx(1.0));
    const Vector3d radial = mesh.vertices[i].normalized();
    // Away from the rim (where the footprint is cut off) symmetry keeps the average radial.
    if (std::acos(radial.z()) < 0.5) CHECK(angle(model->orientation_normals[i], radial) < 3e-3);
  }
}

TEST_CASE("orientation field: measurement noise on a plane is averaged out") {
  geometry::PlaneParams plane;
  plane.size_x = plane.size_y = 0.12;
  plane.divisions_x = plane.divisions_y = 80;
  const auto noisy = geometry::addNoise(geometry::makePlane(plane), 0.0002, 7);
  const auto raw = build(noisy, 0.0, Vector3d::Zero());
  const auto smooth = build(noisy, 0.006, Vector3d::Zero());
  double raw_error = 0.0, smooth_error = 0.0;
  int counted = 0;
  for (std::size_t i = 0; i < noisy.vertices.size(); ++i) {
    if (noisy.vertices[i].head<2>().norm() > 0.04) continue;  // away from the border
    raw_error += angle(raw->orientation_normals[i], Vector3d::UnitZ());
    smooth_error += angle(smooth->orientation_normals[i], Vector3d::UnitZ());
    ++counted;
  }
  REQUIRE(counted > 1000);
  INFO("mean normal error: raw " << raw_error / counted << " rad, smoothed "
                                 << smooth_error / counted);
  CHECK(smooth_error < 0.1 * raw_error);
}

TEST_CASE("orientation field: on the dome it turns slower over the folds, d is untouched") {
  geometry::BrainDomeParams params;
  params.rings = 60;
  const geometry::BrainDome dome(params);
  const Vector3d crown = dome.levelCrown();
  const auto raw = build(dome.mesh(), 0.0, crown);
  const auto smooth = build(dome.mesh(), 0.006, crown);
  const double raw_rate = maxNormalTurnRate(*raw, crown, 0.03);
  const double smooth_rate = maxNormalTurnRate(*smooth, crown, 0.03);
  INFO("max turn rate of the normal: raw " << raw_rate << " rad/m, smoothed " << smooth_rate);
  CHECK(smooth_rate < 0.25 * raw_rate);

  // The signed distance, the closest point and the chart come from the exact mesh either way.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  surface::QueryScratch raw_scratch, smooth_scratch;
  for (int i = 0; i < 2000; ++i) {
    const Vector3d p = crown + Vector3d(u(rng), u(rng), 0.2 * u(rng));
    surface::SurfacePoint a, b;
    REQUIRE(surface::closestPoint(*raw, raw_scratch, p, a));
    REQUIRE(surface::closestPoint(*smooth, smooth_scratch, p, b));
    CHECK(a.signed_distance == b.signed_distance);
    CHECK(a.triangle == b.triangle);
    CHECK((a.s - b.s).norm() == 0.0);
  }
}

// The face-averaged field (faceAveragedOrientationNormals): the tissue normal averaged over a
// 40 x 12 mm probe face, as the closed-loop figures measure alignment.
namespace {

using FaceModel = surface::FaceFootprint::Model;

std::shared_ptr<const surface::SurfaceModel> buildFace(const geometry::TriangleMesh& mesh,
                                                       FaceModel face_model, const Vector3d& origin,
                                                       const Vector3d& length_direction,
                                                       const Vector3d& s1 = Vector3d::UnitX(),
                                                       double sigma = 0.006) {
  surface::SurfaceBuildParams params;
  params.chart.origin = origin;
  params.chart.s1_direction = s1;
  params.chart.focus_radius = 0.04;
  params.orientation_smoothing_m = sigma;
  params.orientation_face = surface::FaceFootprint{face_model, 0.040, 0.012, length_direction, 0.0};
  const auto result = surface::buildSurfaceModel(mesh, params);
  INFO(result.error);
  REQUIRE(result.ok());
  return result.model;
}

// z = amplitude sin(2 pi x / wavelength) over a square: ridges along y.
geometry::TriangleMesh corrugation(double wavelength, double amplitude) {
  geometry::PlaneParams plane;
  plane.size_x = plane.size_y = 0.10;
  plane.divisions_x = plane.divisions_y = 80;
  geometry::TriangleMesh mesh = geometry::makePlane(plane);
  for (Vector3d& v : mesh.vertices) v.z() = amplitude * std::sin(2.0 * M_PI * v.x() / wavelength);
  return mesh;
}

}  // namespace

TEST_CASE("face field: on a sphere it stays radial, a bad face is refused", "[surface][face]") {
  const FaceModel face_model = GENERATE(FaceModel::kArea, FaceModel::kResting);
  const auto mesh = geometry::makeSphereCap({0.08, 0.9, 48});
  const auto model = buildFace(mesh, face_model, Vector3d(0, 0, 0.08), Vector3d(1, -1, 0));
  double worst = 0.0;
  for (std::size_t i = 0; i < model->mesh.vertices.size(); ++i) {
    const Vector3d radial = model->mesh.vertices[i].normalized();
    if (std::acos(radial.z()) < 0.45)
      worst = std::max(worst, angle(model->orientation_normals[i], radial));
  }
  INFO("largest deviation from radial: " << worst * 180.0 / M_PI << " deg");
  // A flat face on a sphere: radial by symmetry, up to the 48-ring facets under the samples.
  CHECK(worst * 180.0 / M_PI < 1.0);
  surface::SurfaceBuildParams params;
  params.orientation_face = surface::FaceFootprint{face_model, 0.04, -0.01, Vector3d::UnitX(), 0.0};
  const auto refused = surface::buildSurfaceModel(mesh, params);
  CHECK_FALSE(refused.ok());
  CHECK(refused.error.find("orientation_face.width_m") != std::string::npos);
}

TEST_CASE("face field: ridges under the face average out along its array, not across",
          "[surface][face]") {
  // 10 mm ridges, 1 mm high (their slopes reach 32 deg): a 40 mm array across them spans four
  // wavelengths and stays level; the 12 mm width across them spans only 1.2 and tilts.
  // The area model's box is on the chart, which measures along the surface: over 32 deg slopes
  // 40 mm of chart are 3.7 wavelengths, not 4, so it gets ridges 0.4 mm high (14 deg).
  const FaceModel face_model = GENERATE(FaceModel::kArea, FaceModel::kResting);
  const auto mesh = corrugation(0.010, face_model == FaceModel::kArea ? 0.0004 : 0.001);
  // The area model averages the Gaussian's normals: a 6 mm Gaussian would flatten the ridges.
  const double sigma = face_model == FaceModel::kArea ? 0.0 : 0.006;
  const auto across_ridges =
      buildFace(mesh, face_model, Vector3d::Zero(), Vector3d::UnitX(), Vector3d::UnitX(), sigma);
  const auto along_ridges =
      buildFace(mesh, face_model, Vector3d::Zero(), Vector3d::UnitY(), Vector3d::UnitX(), sigma);
  double rms_across = 0.0, rms_along = 0.0;
  int counted = 0;
  for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
    if (mesh.vertices[i].head<2>().norm() > 0.025) continue;
    rms_across += std::pow(angle(across_ridges->orientation_normals[i], Vector3d::UnitZ()), 2);
    rms_along += std::pow(angle(along_ridges->orientation_normals[i], Vector3d::UnitZ()), 2);
    ++counted;
  }
  REQUIRE(counted > 1000);
  rms_across = std::sqrt(rms_across / counted) * 180.0 / M_PI;
  rms_along = std::sqrt(rms_along / counted) * 180.0 / M_PI;
  INFO("tilt RMS: array across the ridges " << rms_across << " deg, along them " << rms_along);
  CHECK(rms_across < 1.5);
  CHECK(rms_along > 3.0 * rms_across);
}

TEST_CASE("face field: it moves exactly with the mesh under a rigid motion", "[surface][face]") {
  geometry::BrainDomeParams params;
  params.rings = 40;
  const geometry::BrainDome dome(params);
  const Vector3d crown = dome.levelCrown();
  const Eigen::Matrix3d rotation =
      Eigen::AngleAxisd(0.7, Vector3d(0.3, -0.5, 0.8).normalized()).toRotationMatrix();
  const Vector3d translation(0.41, -0.27, 0.18);
  geometry::TriangleMesh moved = dome.mesh();
  for (Vector3d& v : moved.vertices) v = rotation * v + translation;
  const Vector3d direction(1, -1, 0);
  const FaceModel face_model = GENERATE(FaceModel::kArea, FaceModel::kResting);
  const auto before = buildFace(dome.mesh(), face_model, crown, direction);
  const auto after = buildFace(moved, face_model, rotation * crown + translation,
                               rotation * direction, rotation * Vector3d::UnitX());
  REQUIRE(after->mesh.vertices.size() == before->mesh.vertices.size());
  double worst = 0.0;
  for (std::size_t v = 0; v < before->mesh.vertices.size(); ++v) {
    worst = std::max(
        worst, angle(rotation * before->orientation_normals[v], after->orientation_normals[v]));
  }
  INFO("largest change of the field under the motion: " << worst * 180.0 / M_PI << " deg");
  // Up to round-off: the chart moves by ~1e-7 m, which may carry a vertex over a key cell's
  // border (a neighbouring key, 3 mm away, then speaks for it).
  CHECK(worst * 180.0 / M_PI < 0.05);
}

TEST_CASE("face field (area): the mean of the normals over the face's rectangle, as brute force",
          "[surface][face]") {
  // Bumps 15 x 22 mm, 1 mm high, under a face turned 30 deg from s1: the field at each vertex
  // against the area-weighted normals of every vertex inside the rectangle, summed directly.
  geometry::PlaneParams plane;
  plane.size_x = plane.size_y = 0.12;
  plane.divisions_x = plane.divisions_y = 200;
  geometry::TriangleMesh mesh = geometry::makePlane(plane);
  for (Vector3d& v : mesh.vertices)
    v.z() = 0.001 * std::sin(2.0 * M_PI * v.x() / 0.015) * std::sin(2.0 * M_PI * v.y() / 0.022);
  const double yaw = 30.0 * M_PI / 180.0;
  const Vector3d length_direction(std::cos(yaw), std::sin(yaw), 0.0);
  const auto model =
      buildFace(mesh, FaceModel::kArea, Vector3d::Zero(), length_direction, Vector3d::UnitX(), 0.0);
  REQUIRE(model->mesh.vertices.size() == mesh.vertices.size());
  std::cout << "[face field] area model over " << model->mesh.triangles.size()
            << " triangles: orientation field built in " << model->build_timings.orientation_ms
            << " ms\n";
  std::vector<double> area(mesh.vertices.size(), 0.0);
  for (const Eigen::Vector3i& t : model->mesh.triangles) {
    const auto& m = model->mesh.vertices;
    const double third = (m[t[1]] - m[t[0]]).cross(m[t[2]] - m[t[0]]).norm() / 6.0;
    for (int k = 0; k < 3; ++k) area[static_cast<std::size_t>(t[k])] += third;
  }
  const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw)), across(-std::sin(yaw), std::cos(yaw));
  double error_sq = 0.0, tilt_sq = 0.0;
  int counted = 0;
  for (std::size_t v = 0; v < mesh.vertices.size(); v += 37) {
    const Eigen::Vector2d s = model->chart.s[v];
    if (s.norm() > 0.025) continue;
    Vector3d sum = Vector3d::Zero();
    for (std::size_t w = 0; w < mesh.vertices.size(); ++w) {
      const Eigen::Vector2d r = model->chart.s[w] - s;
      if (std::abs(r.dot(along)) <= 0.020 && std::abs(r.dot(across)) <= 0.006)
        sum += area[w] * model->vertex_normals[w];
    }
    error_sq += std::pow(angle(model->orientation_normals[v], sum.normalized()), 2);
    tilt_sq += std::pow(angle(model->vertex_normals[v], sum.normalized()), 2);
    ++counted;
  }
  REQUIRE(counted > 100);
  const double error_deg = std::sqrt(error_sq / counted) * 180.0 / M_PI;
  const double tilt_deg = std::sqrt(tilt_sq / counted) * 180.0 / M_PI;
  INFO("against brute force " << error_deg << " deg RMS; the mesh's own normals " << tilt_deg);
  CHECK(error_deg < 0.1 * tilt_deg);
  CHECK(error_deg < 0.5);
}
