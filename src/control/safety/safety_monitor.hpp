#pragma once
// The safety monitor: runs every cycle after the controller, independently of it (its own limits
// from the board, its own reactions, no controller state), and may override the controller's
// torque. Faults latch until safetyReset(). Allocation-free after start-up.
//
// Its kinematics are those of the measured joints. The cycle's shared ones (as the surface point
// is shared) are used when the caller passes them for exactly this q: the same model functions on
// the same input give the same numbers, so recomputing them would buy no independence. Without
// them, or when they belong to another q, the monitor computes its own.
//
//   safetyStep(model, data, input, output);   // output.tau goes to the drives
#include <array>
#include <cstdint>
#include <stdexcept>

#include "board/board.hpp"
#include "control/model/model.hpp"
#include "control/safety/event_log.hpp"
#include "control/safety/safety_types.hpp"
#include "control/surface/surface_point.hpp"

namespace ius::safety {

using Vector3 = Eigen::Vector3d;
using Matrix3 = Eigen::Matrix3d;
using JointVector = model::JointVector;

struct SafetyConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Feedback consistency (Watch::kJointFeedback): every window, each joint's displacement must
// match its integrated velocity to within the tolerance (absolute plus a share of the motion).
inline constexpr int kFeedbackWindowCycles = 50;
inline constexpr double kFeedbackToleranceRad = 1.0e-3;
inline constexpr double kFeedbackToleranceShare = 0.2;

struct SafetyModel {
  model::Model robot;
  model::FrameIndex tcp_frame = -1;
  model::FrameIndex camera_frame = -1;  // also kept off the keep-out plane (-1: not checked)
  double period_s = 0.001;
  board::Limits limits;  // every threshold comes from the board
  std::array<Reaction, kWatchCount> reaction{};
  // Reflex retreat: a Cartesian spring to a point retreat_distance along the normal, holding
  // the orientation it had when triggered, plus joint damping.
  double retreat_stiffness = 800.0;     // N/m (board surface stiffness, largest of s1, s2, d)
  double retreat_damping = 60.0;        // N s/m
  double retreat_rot_stiffness = 30.0;  // Nm/rad
  double retreat_rot_damping = 2.0;     // Nm s/rad
  double retreat_speed_m_s = 0.025;     // cap on the spring's pull: half the probe speed limit
  JointVector joint_damping = JointVector::Zero();  // Nm s/rad: retreat and stop-1 braking
};

// From the board and the robot model; throws SafetyConfigError naming a bad field and value.
SafetyModel makeSafetyModel(const board::Board& board, const model::Model& robot);

// The default reaction of each watch.
std::array<Reaction, kWatchCount> defaultReactions();

struct InputStamps {      // time each input was produced, in the clock of SafetyInput::time_s
  double joints_s = 0.0;  // the oldest joint's
  double ft_s = 0.0;
  double mesh_s = 0.0;
  double command_s = 0.0;
  double joints_newest_s = 0.0;  // the newest joint's (below joints_s: taken as equal to it)
};

struct SafetyInput {
  std::int64_t cycle = 0;
  double time_s = 0.0;
  JointVector q = JointVector::Zero();  // measured
  JointVector qdot = JointVector::Zero();
  JointVector tau_command = JointVector::Zero();  // from the controller
  // The board has an F/T sensor: its age is watched whatever the reading's state (a stale or
  // never-received reading is an F/T-age event, counted from the monitor's first cycle).
  bool ft_expected = false;
  bool ft_valid = false;      // the reading is fresh and within range: the force checks use it
  bool ft_saturated = false;  // the reading is at the sensor's range: a force-limit event
  Vector3 force = Vector3::Zero();  // measured contact force on the probe, base frame, N
  // The surface query at the TCP (nullptr or !valid when there is no mesh).
  const surface::SurfacePoint* surface_point = nullptr;
  bool surface_mode = false;    // the controller is in surface impedance (orientation, mesh age)
  InputStamps stamps;           // command_s and mesh_s are watched in surface mode only
  bool overrun = false;         // the previous cycle missed its deadline
  bool operator_stop = false;   // the operator asked for a stop: category 1, latched until reset
  bool drive_disabled = false;  // a drive left Operation Enabled while torque was commanded
  // Optional: forwardKinematics and computeGravity of the same robot model, done this cycle
  // (controller::updateKinematics does both). Used only if its q equals q.
  const model::Data* kinematics = nullptr;
};

struct SafetyOutput {
  JointVector tau = JointVector::Zero();
  bool torque_enabled = true;
  SafetyState state = SafetyState::kNormal;
  bool warning = false;       // a warn-level watch is active
  bool clamped = false;       // the command was clamped this cycle
  double normal_force = 0.0;  // |F . n| as evaluated
};

struct SafetyData {
  model::Data robot;  // own kinematics, when the input brings none for its q
  JointVector gravity_torque = JointVector::Zero();
  model::Jacobian tcp_jacobian = model::Jacobian::Zero();
  model::Transform tcp_pose;
  SafetyState state = SafetyState::kNormal;
  Watch cause = Watch::kReset;             // the watch that latched the current state
  std::array<bool, kWatchCount> active{};  // for recording rising edges only
  // Logged since the last reset: while latched, a watch's later crossings are only counted, so
  // the log after a latch holds at most kWatchCount events and the cause is never pushed out.
  std::array<bool, kWatchCount> logged_since_reset{};
  std::size_t repeat_crossings = 0;  // crossings not logged for that reason
  int consecutive_overruns = 0;
  bool started = false;       // the first cycle has run
  double start_time_s = 0.0;  // its time: inputs never received are aged from here
  int feedback_cycles = 0;    // into the current consistency window
  JointVector feedback_q_start = JointVector::Zero();
  JointVector feedback_integral = JointVector::Zero();  // of qdot over the window
  double stop1_start_s = 0.0;
  Vector3 retreat_target = Vector3::Zero();
  Matrix3 retreat_rotation = Matrix3::Identity();
  JointVector tau_previous = JointVector::Zero();
  bool has_previous = false;
  EventLog log;
};

static_assert(kWatchCount + 1 < EventLog::kCapacity,
              "the events after a latch (one per watch, and the reset) must fit the log");

void initSafetyData(const SafetyModel& model, SafetyData& data);

SafetyState safetyStep(const SafetyModel& model, SafetyData& data, const SafetyInput& input,
                       SafetyOutput& output);

// Clears the latched fault (the watches are evaluated afresh next cycle) and logs the reset.
void safetyReset(SafetyData& data, std::int64_t cycle);

}  // namespace ius::safety
