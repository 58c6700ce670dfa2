#pragma once
// The image measure image-guided contact decides on: the echo fraction of the central lines,
// 1 - CE_sl / -log(1e-9) with the scan-line measure's echo mask (scan_line_measure.hpp), i.e.
// the fraction of the central lines' depth (below the lens reverberation) that shows echo. The
// paper's criterion CE_sl < 0.5 is an echo fraction above 0.976 (the board's
// ultrasound.contact.confidence_threshold). Measured on the sim board's dome
// (tests/ultrasound/contact/test_contact_measure.cpp): 0.00 without contact, 0.53 at 46 %
// central coupling, 0.94 at 89 %, 1.00 at full coupling; the mean central Karamalis confidence
// at the board's settings is 0.12 without contact and 0.11-0.13 coupled, so it does not decide.
#include "ultrasound/confidence/scan_line_measure.hpp"

namespace ius::ultrasound {

// Rows above this are the lens reverberation (~9 mm at the board's 0.1 mm rows).
constexpr int kContactFirstRow = 90;

double centralEchoFraction(const UsImage& image, double central_fraction,
                           int first_row = kContactFirstRow);

}  // namespace ius::ultrasound
