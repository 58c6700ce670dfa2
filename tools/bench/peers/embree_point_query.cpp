#include "bench/peers/embree_point_query.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "control/surface/closest_point.hpp"

namespace ius::bench::peers {
namespace {

struct QueryState {
  const geometry::TriangleMesh* mesh;
  Eigen::Vector3d p;
  PeerAnswer best;
  double best_distance;
};

float prunedRadius(double distance) {
  return static_cast<float>(distance * (1.0 + 1e-6) + 1e-7);
}

double distanceToTriangle(const geometry::TriangleMesh& mesh, const Eigen::Vector3d& p, int t,
                          Eigen::Vector3d& point) {
  const Eigen::Vector3i& tri = mesh.triangles[static_cast<std::size_t>(t)];
  point = surface::closestPointOnTriangle(p, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                          mesh.vertices[tri[2]])
              .point;
  return (point - p).norm();
}

bool exactTriangleCallback(RTCPointQueryFunctionArguments* args) {
  auto* state = static_cast<QueryState*>(args->userPtr);
  Eigen::Vector3d point;
  const double distance =
      distanceToTriangle(*state->mesh, state->p, static_cast<int>(args->primID), point);
  if (distance >= state->best_distance) return false;
  state->best_distance = distance;
  state->best.point = point;
  state->best.triangle = static_cast<int>(args->primID);
  args->query->radius = prunedRadius(distance);
  return true;
}

}  // namespace

EmbreePointQuery::EmbreePointQuery(const geometry::TriangleMesh& mesh) : mesh_(mesh) {
  device_ = rtcNewDevice("threads=1");
  if (device_ == nullptr) throw std::runtime_error("embree: rtcNewDevice failed");
  scene_ = rtcNewScene(device_);
  rtcSetSceneBuildQuality(scene_, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               mesh.vertices.size()));
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v) {
    for (int k = 0; k < 3; ++k) vertices[3 * v + k] = static_cast<float>(mesh.vertices[v][k]);
  }
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), mesh.triangles.size()));
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    for (int k = 0; k < 3; ++k) indices[3 * t + k] = static_cast<unsigned>(mesh.triangles[t][k]);
  }
  rtcCommitGeometry(geometry);
  rtcAttachGeometry(scene_, geometry);
  rtcReleaseGeometry(geometry);
  rtcCommitScene(scene_);
}

EmbreePointQuery::~EmbreePointQuery() {
  rtcReleaseScene(scene_);
  rtcReleaseDevice(device_);
}

PeerAnswer EmbreePointQuery::closest(const Eigen::Vector3d& p, int warm_triangle) {
  QueryState state{&mesh_, p, {}, std::numeric_limits<double>::infinity()};
  RTCPointQuery query;
  query.x = static_cast<float>(p.x());
  query.y = static_cast<float>(p.y());
  query.z = static_cast<float>(p.z());
  query.time = 0.0f;
  query.radius = std::numeric_limits<float>::infinity();
  if (warm_triangle >= 0) {
    state.best_distance = distanceToTriangle(mesh_, p, warm_triangle, state.best.point);
    state.best.triangle = warm_triangle;
    query.radius = prunedRadius(state.best_distance);
  }
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(scene_, &query, &context, exactTriangleCallback, &state);
  return state.best;
}

}  // namespace ius::bench::peers
