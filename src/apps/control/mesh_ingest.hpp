#pragma once
// ius-control's non-RT mesh ingest: polls the mesh channel, checks each new mesh's plausibility,
// keeps the last good one, and hands it to the RT side only when MeshSwapPolicy allows it
// (deferred meshes are retried on later polls).
//
// Contract:
//   - A mesh the channel rejects (validation), the plausibility check refuses, or the surface
//     build refuses counts as rejected, once, with its reason in lastError() and printed once;
//     the surface in use stays. swapped() counts only meshes that became the RT surface.
//   - A writer that restarts (unlinks and recreates its region, or re-initialises it in place)
//     is noticed on the next poll (MeshReader::checkChannel) and the channel is reopened; its
//     meshes then go through the same path. A writer that is gone leaves the surface in place.
//   - Log lines name the state once when it changes, never every poll.
#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "geometry/triangle_mesh.hpp"
#include "ipc/mesh_channel.hpp"
#include "ipc/mesh_swap_policy.hpp"

namespace ius::apps {

struct MeshIngestHooks {
  // Is the probe in contact now (from the RT loop's status)?
  std::function<bool()> in_contact;
  // Signed distance of the current probe point to `mesh` (nullopt if unknown).
  std::function<std::optional<double>(const geometry::TriangleMesh& mesh)> distance_to;
  // Plausibility of a mesh the channel accepted, before it may wait for a swap: nullopt if
  // plausible, else why not (the mesh is dropped). SurfaceSwap::checkPlausible.
  std::function<std::optional<std::string>(const geometry::TriangleMesh& mesh)> check;
  // Makes `mesh` the RT loop's surface: nullopt if it did, else why not (e.g. the surface build
  // refused it; the surface in use is unchanged). SurfaceSwap::swapIn.
  std::function<std::optional<std::string>(const geometry::TriangleMesh& mesh)> try_swap_in;
};

class MeshIngest {
 public:
  MeshIngest(std::string shm_name, MeshIngestHooks hooks, double max_distance_change_m);
  ~MeshIngest();
  MeshIngest(const MeshIngest&) = delete;
  MeshIngest& operator=(const MeshIngest&) = delete;

  // Runs step() every 20 ms on a thread until stop().
  void start();
  void stop();
  // One poll: (re)open the channel if needed, take a new mesh, check it, swap when allowed.
  // Tests call it directly instead of start() (never both).
  void step();

  std::uint64_t swapped() const { return swapped_.load(); }
  std::uint64_t rejected() const { return rejected_.load(); }
  std::uint64_t reopened() const { return reopened_.load(); }  // channels replaced by a new writer
  std::string lastError() const;  // the last rejection's reason ("" if none yet)
  bool hasPending() const { return pending_ != nullptr; }  // step() thread or tests only

 private:
  void openOrReopen();
  void reject(const std::string& reason);
  void sayOnce(const std::string& line);  // prints when it differs from the last status line

  std::string shm_name_;
  MeshIngestHooks hooks_;
  double max_distance_change_m_;
  std::unique_ptr<ipc::MeshReader> reader_;
  std::shared_ptr<const geometry::TriangleMesh> current_;  // the RT loop's surface mesh
  std::shared_ptr<const geometry::TriangleMesh> pending_;  // plausible, waiting for a safe swap
  std::uint64_t pending_version_ = 0;
  std::string last_status_line_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> swapped_{0};
  std::atomic<std::uint64_t> rejected_{0};
  std::atomic<std::uint64_t> reopened_{0};
  mutable std::mutex error_mutex_;
  std::string last_error_;
};

}  // namespace ius::apps
