#pragma once
// ius-control's non-RT mesh ingest: polls the mesh channel, keeps the last good mesh, and hands
// a new one to the RT side only when MeshSwapPolicy allows it (deferred meshes are retried).
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "geometry/triangle_mesh.hpp"
#include "ipc/mesh_swap_policy.hpp"

namespace ius::apps {

struct MeshIngestHooks {
  // Is the probe in contact now (from the RT loop's status)?
  std::function<bool()> in_contact;
  // Signed distance of the current probe point to `mesh` (nullopt if unknown).
  // WIRING: surface::closestPoint on a SurfaceModel built from the mesh.
  std::function<std::optional<double>(const geometry::TriangleMesh& mesh)> distance_to;
  // Makes `mesh` the RT loop's surface. WIRING: surface::SurfaceSlot::publish(buildSurfaceModel).
  std::function<void(std::shared_ptr<const geometry::TriangleMesh> mesh)> swap_in;
};

class MeshIngest {
 public:
  MeshIngest(std::string shm_name, MeshIngestHooks hooks, double max_distance_change_m);
  ~MeshIngest();
  void start();
  void stop();
  std::uint64_t swapped() const { return swapped_.load(); }
  std::uint64_t rejected() const { return rejected_.load(); }

 private:
  void run();

  std::string shm_name_;
  MeshIngestHooks hooks_;
  double max_distance_change_m_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> swapped_{0};
  std::atomic<std::uint64_t> rejected_{0};
};

}  // namespace ius::apps
