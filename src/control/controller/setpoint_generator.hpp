#pragma once
// rho_d in the RT loop: a queue of waypoints in (s1, s2, d, psi) joined by straight segments,
// each travelled rest-to-rest with a jerk-limited profile. Every channel keeps its own velocity,
// acceleration and jerk limit (tangent (s1, s2) as one planar speed, normal d, rotation psi).
// Pushing and stepping allocate nothing; a push that does not fit is refused as a whole.
#include <cstdint>
#include <limits>
#include <stdexcept>

#include <Eigen/Core>

#include "board/board.hpp"
#include "control/controller/jerk_limited_profile.hpp"
#include "control/controller/waypoint_ring.hpp"

namespace ius::controller {

using Vector2 = Eigen::Vector2d;
using Vector4 = Eigen::Vector4d;  // (s1, s2, d, psi)

struct SetpointLimits {
  MotionLimits tangent{0.01, 0.05, 0.5};  // m/s, m/s^2, m/s^3 in (s1, s2)
  MotionLimits normal{0.005, 0.02, 0.2};  // along d
  MotionLimits rotation{0.5, 1.0, 10.0};  // psi: rad/s, rad/s^2, rad/s^3
};

struct SetpointConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The board's scan limits, with the tangent and normal speeds capped by the probe speed limit.
SetpointLimits setpointLimitsFromBoard(const board::Board& board);

struct Waypoint {
  Vector4 target = Vector4::Zero();
  double tangent_speed = 0.0;  // m/s for this segment; 0 = the tangent limit
};

struct RasterSpec {
  Vector2 start = Vector2::Zero();  // first line's start in (s1, s2)
  double direction_rad = 0.0;       // of the lines in the (s1, s2) plane
  double line_length_m = 0.0;
  double line_spacing_m = 0.0;  // between lines, to the left of the direction
  int line_count = 0;
  double speed_m_s = 0.0;  // along the lines and between them
};

enum class PushResult : std::uint8_t {
  kOk,
  kBufferFull,  // not enough free waypoints: nothing was queued
  kNonFinite,   // a coordinate or speed is NaN/Inf
  kBadSpeed,    // speed < 0
  kBadRaster,   // line_count < 1, length or spacing < 0
};

const char* toString(PushResult result);

struct Setpoint {
  Vector4 position = Vector4::Zero();
  Vector4 velocity = Vector4::Zero();
  Vector4 acceleration = Vector4::Zero();
  Vector4 jerk = Vector4::Zero();
};

class SetpointGenerator {
 public:
  static constexpr std::size_t kCapacity = 128;

  // Throws SetpointConfigError naming the field when a limit is not finite and > 0.
  explicit SetpointGenerator(const SetpointLimits& limits);

  // Drops every waypoint and holds at `current` (e.g. the measured rho when a scan starts).
  void reset(const Vector4& current);

  PushResult push(const Waypoint& waypoint);
  // To height d = height above (s1, s2): rise (or stay) first, move across, then descend, so the
  // probe never moves sideways closer to the surface than it already is.
  // psi_rad (finite): the probe turns to it while it moves across (NaN: keeps its psi).
  PushResult pushApproach(const Vector2& s, double height, double speed_m_s = 0.0,
                          double psi_rad = std::numeric_limits<double>::quiet_NaN());
  // Changes d only (e.g. into contact), at the normal limits.
  PushResult pushDepth(double d);
  // Boustrophedon raster at the last queued d and psi.
  PushResult pushRaster(const RasterSpec& raster);

  // Advances by dt and writes rho_d with its derivatives.
  void step(double dt, Setpoint& out);

  std::size_t queued() const { return queue_.size(); }
  std::size_t freeSlots() const { return queue_.free(); }
  bool idle() const { return !moving_ && queue_.empty(); }
  // The last queued target (or the hold point): where the generator ends up.
  const Vector4& finalTarget() const { return final_target_; }
  const SetpointLimits& limits() const { return limits_; }

 private:
  void startNextSegment();
  PushResult validate(const Waypoint& waypoint) const;

  SetpointLimits limits_;
  WaypointRing<Waypoint, kCapacity> queue_;
  Vector4 segment_start_ = Vector4::Zero();
  Vector4 segment_delta_ = Vector4::Zero();
  JerkLimitedProfile profile_;  // over the normalised path parameter u in [0, 1]
  double segment_time_ = 0.0;
  bool moving_ = false;
  Vector4 final_target_ = Vector4::Zero();
};

}  // namespace ius::controller
