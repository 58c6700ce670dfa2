#include "ultrasound/contact/image_guided_contact.hpp"

namespace ius::ultrasound {

const char* toString(ContactPhase phase) {
  switch (phase) {
    case ContactPhase::kRamping:
      return "ramping";
    case ContactPhase::kReached:
      return "reached";
    case ContactPhase::kFailed:
      return "failed";
  }
  return "?";
}

const char* toString(ContactFailure failure) {
  switch (failure) {
    case ContactFailure::kNone:
      return "none";
    case ContactFailure::kMaxDepth:
      return "max depth reached before the image threshold";
    case ContactFailure::kMaxForce:
      return "force limit reached before the image threshold";
  }
  return "?";
}

ContactState stepContact(const board::UsContact& params, const ContactState& current,
                         const ContactObservation& observation) {
  if (current.phase != ContactPhase::kRamping) return current;
  ContactState next = current;
  if (observation.force_n >= params.force_max_n) {
    next.phase = ContactPhase::kFailed;
    next.failure = ContactFailure::kMaxForce;
    next.d_d = current.d_d + params.step_m;
    return next;
  }
  if (!observation.settled) return next;
  if (observation.quality >= params.confidence_threshold) {
    next.phase = ContactPhase::kReached;
    return next;
  }
  const double lower = current.d_d - params.step_m;
  if (lower < -params.max_depth_m) {
    next.phase = ContactPhase::kFailed;
    next.failure = ContactFailure::kMaxDepth;
    return next;
  }
  next.d_d = lower;
  return next;
}

}  // namespace ius::ultrasound
