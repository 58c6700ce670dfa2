#pragma once
// An operator command as the RT side receives it: fixed size, trivially copyable, so it travels
// through an SPSC ring. The text form is docs/command-protocol.md; parseCommand() turns a line
// into one of these.
#include <array>
#include <cstdint>
#include <limits>

namespace ius::runtime {

enum class CommandType : std::uint8_t {
  kHold,        // hold: joint impedance at the current joint position
  kGravity,     // gravity: gravity compensation (hand guiding)
  kMoveJoints,  // move_joints q1..q7 duration: jerk-limited joint move
  kApproach,    // approach s1 s2 height: go above surface point (s1, s2) at height along the normal
  kContact,     // contact d_d: surface impedance, distance setpoint d_d (negative: into tissue)
  kRaster,      // raster s1 s2 length width spacing speed: boustrophedon scan in surface coords
  kStop,        // stop: category-1 controlled stop
  kReset,       // reset: clear a latched stop or fault
  kStatus,      // status: answered by the non-RT side, never queued
  kPath,        // path speed s1 s2 [s1 s2 ...]: append in-contact segments (never a mode itself)
};

struct RasterPattern {
  double s1_start_m = 0.0;  // corner of the scanned patch in surface coordinates
  double s2_start_m = 0.0;
  double length_m = 0.0;   // along s1, each line
  double width_m = 0.0;    // along s2, across the lines
  double spacing_m = 0.0;  // between lines
  double speed_m_s = 0.0;  // along the lines
};

// `path`: straight segments through up to kMaxPathPoints surface points, appended to the
// setpoints at the current d and psi.
inline constexpr int kMaxPathPoints = 24;

struct PathPoints {
  std::array<double, kMaxPathPoints> s1_m{};
  std::array<double, kMaxPathPoints> s2_m{};
  int count = 0;           // points used, 1..kMaxPathPoints
  double speed_m_s = 0.0;  // along every segment
};

struct Command {
  CommandType type = CommandType::kHold;
  std::uint64_t sequence = 0;                     // set by the command server, for replies/logs
  std::array<double, 7> joints_rad{};             // move_joints
  double duration_s = 0.0;                        // move_joints
  double s1_m = 0.0, s2_m = 0.0, height_m = 0.0;  // approach
  // approach's optional psi (rad): the probe's rotation about the normal over the target (the
  // array across the scan lines); NaN: keep the current psi.
  double psi_rad = std::numeric_limits<double>::quiet_NaN();
  double distance_m = 0.0;  // contact d_d
  RasterPattern raster;     // raster
  PathPoints path;          // path
};

const char* toString(CommandType type) noexcept;

}  // namespace ius::runtime
