#include "control/runtime/command_result.hpp"

#include <cstdio>

namespace ius::runtime {

const char* toString(Refusal refusal) noexcept {
  switch (refusal) {
    case Refusal::kNone:
      return "none";
    case Refusal::kSafetyLatched:
      return "safety_latched";
    case Refusal::kRestarted:
      return "restarted";
    case Refusal::kDrivesDisabled:
      return "drives_disabled";
    case Refusal::kNoFeedback:
      return "no_feedback";
    case Refusal::kNoMesh:
      return "no_mesh";
    case Refusal::kNotOnSurface:
      return "not_on_surface";
    case Refusal::kOrientation:
      return "orientation";
    case Refusal::kNotTared:
      return "not_tared";
    case Refusal::kNotInContactMode:
      return "not_in_contact";
    case Refusal::kJointPosition:
      return "joint_position";
    case Refusal::kJointVelocity:
      return "joint_velocity";
    case Refusal::kJointAcceleration:
      return "joint_acceleration";
    case Refusal::kProbeSpeed:
      return "probe_speed";
    case Refusal::kSetpointRejected:
      return "setpoint_rejected";
    case Refusal::kResetRefused:
      return "reset_refused";
    case Refusal::kNotAcknowledged:
      return "not_acknowledged";
    case Refusal::kWaypointsFull:
      return "waypoints_full";
  }
  return "unknown";
}

namespace {

std::string number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string reason(const CommandResult& r) {
  const std::string joint = "q" + std::to_string(r.index + 1);
  switch (r.refusal) {
    case Refusal::kNone:
      return "";
    case Refusal::kSafetyLatched:
      return "a safety stop is latched (state " + number(r.value) + "): send reset first";
    case Refusal::kRestarted:
      return "state = restarted: the controller has (re)started, send reset before any motion";
    case Refusal::kDrivesDisabled:
      return "drives = disabled: the drives are not in Operation Enabled, send reset";
    case Refusal::kNoFeedback:
      return "joints = no feedback: no complete joint feedback yet";
    case Refusal::kNoMesh:
      return "mesh = none: no surface model has been ingested";
    case Refusal::kNotOnSurface:
      return "surface point = invalid: the probe is not over the charted surface";
    case Refusal::kOrientation:
      return "orientation = " + number(r.value) + " rad is above the watch's " + number(r.limit) +
             " rad: align the probe first";
    case Refusal::kNotTared:
      return "ft_tare = none: the F/T sensor has not been tared out of contact";
    case Refusal::kNotInContactMode:
      return "mode = not in contact: send contact before " + std::string(toString(r.type));
    case Refusal::kJointPosition:
      return joint + " = " + number(r.value) + " rad is outside the joint range (limit " +
             number(r.limit) + " rad)";
    case Refusal::kJointVelocity:
      return joint + " peak velocity = " + number(r.value) + " rad/s is above the limit " +
             number(r.limit) + " rad/s: lengthen the duration";
    case Refusal::kJointAcceleration:
      return joint + " peak acceleration = " + number(r.value) + " rad/s^2 is above the limit " +
             number(r.limit) + " rad/s^2: lengthen the duration";
    case Refusal::kProbeSpeed:
      return "probe peak speed = " + number(r.value) + " m/s is above the limit " +
             number(r.limit) + " m/s: lengthen the duration";
    case Refusal::kSetpointRejected:
      return "setpoints = rejected (code " + number(r.value) + ") by the setpoint generator";
    case Refusal::kResetRefused:
      return "drives = not re-enabled" +
             (r.index >= 0 ? std::string(" (joint ") + joint + ")" : std::string()) +
             ": the CiA 402 fault reset / enable did not complete";
    case Refusal::kNotAcknowledged:
      return "rt_loop = no answer within " + number(r.value) + " s: the RT loop is not running";
    case Refusal::kWaypointsFull:
      return "points = " + number(r.value) + " do not fit: " + std::to_string(r.index) + " of " +
             number(r.limit) + " waypoints free";
  }
  return "unknown refusal";
}

}  // namespace

std::string describeCommandResult(const CommandResult& result) {
  if (result.refusal == Refusal::kNone) {
    return "ok " + std::string(toString(result.type)) + " " + std::to_string(result.sequence);
  }
  return "error " + std::string(toString(result.type)) + ": " + reason(result);
}

}  // namespace ius::runtime
