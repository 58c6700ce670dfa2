#pragma once
// The ultrasound phantom as geometry: the board's phantom description (boards/sim/phantom.yaml,
// board::UsPhantom) turned into the ground truth that the B-mode simulator images and the tests
// and the 3D compounding check against. One description, so the plant's tissue surface (the
// brain dome), the images and the truth cannot disagree.
//
// Frame: the phantom's own (the dome's: z up, standing on z = 0), metres. baseTPhantom() places
// it in the robot base frame. Regions: an inclusion index (>= 0; inclusions never overlap and
// lie inside the body, checked on construction), kBody (gelatine), kSupport (the table, z < 0)
// or kOutside (air / coupling gel above the body).
//
// Construction throws std::invalid_argument naming the phantom file, the inclusion's entry and
// by how much it misses when an inclusion is not covered by at least kMinCover of tissue. Queries
// are const, allocation-free and thread-safe.
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "board/board.hpp"
#include "geometry/brain_dome.hpp"

namespace ius::ultrasound {

class Phantom {
 public:
  static constexpr int kBody = -1;
  static constexpr int kSupport = -2;
  static constexpr int kOutside = -3;
  static constexpr double kMinCover = 1.0e-3;  // tissue around every inclusion (m)

  explicit Phantom(const board::UsPhantom& description);
  // The board's phantom file (board::loadUsPhantom: BoardError for a bad file); throws
  // std::invalid_argument when the board names none.
  static Phantom fromBoard(const board::Board& board);

  const board::UsPhantom& description() const { return description_; }
  Eigen::Isometry3d baseTPhantom() const { return base_T_phantom_; }

  // --- ground truth (phantom frame) ---
  int regionAt(const Eigen::Vector3d& p) const;
  int inclusionAt(const Eigen::Vector3d& p) const;  // -1: in no inclusion
  bool insideBody(const Eigen::Vector3d& p) const;  // tissue (gelatine or an inclusion)
  // Height of the body's top at (x, y); NaN outside the dome's footprint.
  double surfaceHeight(double x, double y) const;
  // Outward unit normal of the top surface at (x, y) (finite differences on the dome).
  Eigen::Vector3d surfaceNormal(double x, double y) const;
  // The material of a region (kOutside has none: returns nullptr).
  const board::UsMaterial* material(int region) const;

  int inclusionCount() const { return static_cast<int>(description_.inclusions.size()); }
  const board::UsInclusion& inclusion(int i) const { return description_.inclusions[i]; }
  const Eigen::Isometry3d& phantomTInclusion(int i) const { return inclusions_[i].pose; }
  bool insideInclusion(int i, const Eigen::Vector3d& p) const;
  Eigen::Vector3d inclusionCentroid(int i) const { return inclusions_[i].pose.translation(); }
  double inclusionVolume(int i) const;               // m^3
  double inclusionLargestExtent(int i) const;        // largest diameter / diagonal (m)
  Eigen::AlignedBox3d inclusionBounds(int i) const;  // tight axis-aligned box
  // Where the ray o + t d (d unit) is inside inclusion i: [t0, t1] with t0 < t1; false if it
  // misses. t may be negative (behind o).
  bool intersectInclusion(int i, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double& t0,
                          double& t1) const;
  // Outward unit normal of inclusion i's surface nearest p.
  Eigen::Vector3d inclusionNormal(int i, const Eigen::Vector3d& p) const;

 private:
  struct Solid {
    Eigen::Isometry3d pose;     // phantom_T_inclusion
    Eigen::Isometry3d inverse;  // inclusion_T_phantom
    Eigen::Vector3d scale;      // ellipsoid semi-axes, or (r, r, L/2) for a cylinder
    board::UsShape shape = board::UsShape::kEllipsoid;
  };
  void checkCover() const;

  board::UsPhantom description_;
  Eigen::Isometry3d base_T_phantom_ = Eigen::Isometry3d::Identity();
  geometry::BrainDome dome_;
  std::vector<Solid> inclusions_;
};

// A voxel grid for masks: voxel (i, j, k) has its centre at phantom_T_grid * (i, j, k) * spacing;
// masks are x fastest, then y, then z. For a grid in the base frame use
// phantom_T_grid = phantom.baseTPhantom().inverse() * base_T_grid.
struct VoxelGrid {
  Eigen::Isometry3d phantom_T_grid = Eigen::Isometry3d::Identity();
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
  double spacing_m = 3.0e-4;
};

// 1 where the voxel centre lies inside the inclusion, else 0.
std::vector<std::uint8_t> inclusionMask(const Phantom& phantom, int inclusion,
                                        const VoxelGrid& grid);
// Phantom::regionAt for every voxel centre (int8: inclusion index, or kBody/kSupport/kOutside).
std::vector<std::int8_t> regionLabels(const Phantom& phantom, const VoxelGrid& grid);

}  // namespace ius::ultrasound
