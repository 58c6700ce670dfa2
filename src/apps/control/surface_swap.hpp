#pragma once
// The swap-in step of ius-control's mesh ingest: a mesh the channel accepted is checked for
// plausibility against the scene (geometry/mesh_plausibility.hpp, limits from the board), then
// built into a SurfaceModel (chart origin: the vertex highest along the expected up, i.e. the
// top of the phantom; chart and smoothing from the board's scan section) and published to the
// SurfaceSlot the RT loop reads. Both steps see the mesh welded with the board's
// scan.weld_tolerance_m; the build then cuts the scan region facing up out of it (a closed mesh
// is accepted and cut) and Loop-subdivides facets over scan.smooth_max_edge_m. A mesh refused by
// either step leaves the slot unchanged and the reason is returned for MeshIngest to count and
// print. Non-RT; the methods may be called from different threads (the plane is set by whoever
// localises it, the ingest checks).
#include <Eigen/Core>
#include <mutex>
#include <optional>
#include <string>

#include "apps/control/mesh_ingest.hpp"
#include "board/board.hpp"
#include "control/surface/surface_slot.hpp"
#include "geometry/mesh_plausibility.hpp"
#include "geometry/triangle_mesh.hpp"

namespace ius::apps {

// The board's share of the plausibility limits: up is the keep-out (table) plane's normal, the
// mesh centre must lie in the robot workspace, and the size floor is the scan region (extent at
// least the chart focus radius, area at least a quarter of the focus disc).
geometry::PlausibilityLimits plausibilityLimitsFromBoard(const board::Board& board);

class SurfaceSwap {
 public:
  SurfaceSwap(const board::Board& board, surface::SurfaceSlot& slot);
  SurfaceSwap(const board::Board& board, surface::SurfaceSlot& slot,
              const geometry::PlausibilityLimits& limits);

  // The localised plane (e.g. perception's marker plane, base frame): up becomes its unit
  // normal, and the mesh must be centred within limits().max_centre_offset_m of `centre`.
  void setLocalisedPlane(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal);

  // nullopt if `mesh` (validated) is plausible, else "plausibility: <check>: <value> ...".
  std::optional<std::string> checkPlausible(const geometry::TriangleMesh& mesh) const;
  // Builds and publishes `mesh`: nullopt if it is the RT surface now, else
  // "surface build: <error>" and the slot is unchanged.
  std::optional<std::string> swapIn(const geometry::TriangleMesh& mesh);

  // Sets hooks.check and hooks.try_swap_in to this object (which must outlive the ingest).
  void attachTo(MeshIngestHooks& hooks);

  geometry::PlausibilityLimits limits() const;

 private:
  const board::Board& board_;
  surface::SurfaceSlot& slot_;
  mutable std::mutex limits_mutex_;
  geometry::PlausibilityLimits limits_;
};

}  // namespace ius::apps
