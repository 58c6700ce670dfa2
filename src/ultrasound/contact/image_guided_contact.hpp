#pragma once
// Image-guided contact establishment (issue 12 item 4): the image decides the contact depth.
// Once per image the controller looks at the image's contact measure and the measured normal
// force and returns the next distance setpoint d_d (surface frame: negative into the tissue).
// An image taken while the probe is still on its way to the last d_d (`settled` false: the
// setpoint generator moves rho_d to a new d_d along its own profile) only has its force
// checked; d_d holds.
//   - ramping: d_d goes down by step_m per image while the measure is below the threshold;
//   - reached: the measure reached the threshold; d_d holds where it is;
//   - failed:  the force reached force_max_n (d_d backs off one step: the last setpoint whose
//              force was below it) or the next step would pass -max_depth_m (d_d holds);
//              the reason says which.
// Reached and failed are final: further steps hold d_d. The force check comes before the image
// check, so a good image at a too-high force is still a failure: force_max_n, below the
// board's contact limit (checked by the board loader), is never exceeded by the setpoints.
// Pure, allocation-free, RT-safe.
#include "board/board.hpp"

namespace ius::ultrasound {

enum class ContactPhase { kRamping, kReached, kFailed };
enum class ContactFailure { kNone, kMaxDepth, kMaxForce };
const char* toString(ContactPhase phase);
const char* toString(ContactFailure failure);

struct ContactState {
  ContactPhase phase = ContactPhase::kRamping;
  ContactFailure failure = ContactFailure::kNone;
  double d_d = 0.0;  // the setpoint to command (m)
};

// The measure of one image: `quality` is compared with the threshold (higher is better
// contact), `force_n` is the normal force at the image's time, `settled` whether the probe had
// reached the current d_d when the image was taken.
struct ContactObservation {
  double quality = 0.0;
  double force_n = 0.0;
  bool settled = true;
};

// The next state from the current one (its d_d is the setpoint the image was taken at).
ContactState stepContact(const board::UsContact& params, const ContactState& current,
                         const ContactObservation& observation);

}  // namespace ius::ultrasound
