#pragma once
// How well the scan followed the real tissue, measured against the phantom's ground truth (the
// undeformed surface ius-sim's plant holds), never against the controller's own estimates: the
// controller only knows the perceived mesh and its smoothed orientation field.
//   - d error: the probe tip's signed distance to the true surface (along the true normal at
//     the point under it) against the impedance's rest point d_eq = d_d + F_n / K_d, over the
//     scan's in-contact cycles: how well the controller realised its impedance on the real
//     tissue. Against d_d itself it also holds the deflection F_n / K_d the compliance is there
//     for (reported beside it);
//   - normal error: the angle between the probe axis and the true surface normal averaged over
//     the probe face (a grid over face_length x face_width, the points on the dome's top).
// Force figures come from the same telemetry: the largest normal force of the whole run and the
// mean in the scan.
#include "board/board.hpp"
#include "geometry/triangle_mesh.hpp"
#include "orchestrator/run/telemetry_table.hpp"
#include "ultrasound/phantom/phantom.hpp"

namespace ius::orchestrator {

struct ScanTruth {
  std::size_t samples = 0;        // in-contact cycles of the window
  double d_rms_m = 0.0;           // against d_eq
  double d_setpoint_rms_m = 0.0;  // against d_d (includes the deflection)
  double normal_error_rms_deg = 0.0;
  double max_force_n = 0.0;      // whole run
  double contact_force_n = 0.0;  // mean over the window's in-contact cycles
};

// Over the rows with t_from_s <= t_s <= t_to_s and in_contact. Throws OrchestratorError when the
// telemetry lacks a column.
ScanTruth measureAgainstPhantom(const TelemetryTable& telemetry, const ultrasound::Phantom& phantom,
                                const board::Board& board, double t_from_s, double t_to_s);

// The perceived mesh against the true surface: RMS over its vertices over the dome of their
// distance to it (height difference along the true normal), vertices on the table left out.
double meshErrorRms(const geometry::TriangleMesh& mesh, const ultrasound::Phantom& phantom);

// The true surface normal (base frame) averaged over the probe face at base_T_probe; NaN when
// no face point lies over the dome.
Eigen::Vector3d faceAveragedNormal(const ultrasound::Phantom& phantom,
                                   const Eigen::Isometry3d& base_T_probe, double face_length_m,
                                   double face_width_m);

}  // namespace ius::orchestrator
