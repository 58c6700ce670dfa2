#pragma once
// The closed-loop figures of a hold and a raster on a ClosedLoopRig, as issue 14 defines them
// (and the demo and the closed-loop tests measure them): contact at d_d, hold, then a raster in
// (s1, s2) from where the probe is. Per cycle of the raster:
//   - |d - d_d|: d is the TCP's signed distance to the controller's surface (what the impedance
//     tracks); also against the tissue's exact mesh (d_tissue);
//   - alignment: the probe axis against the tissue's normal averaged over the probe face
//     (ClosedLoopRig::faceAveragedTissueNormal), the orientation a flat face can have;
//   - the largest one-cycle change of any joint torque command.
// The hold's figures are over its last `hold_window_s`. Runs the rig; not for the RT path.
#include <string>

#include "control/runtime/command.hpp"
#include "sim/procedure/closed_loop_rig.hpp"

namespace ius::procedure {

struct ScanPlan {
  double contact_distance_m = -0.001;  // d_d of the hold and the raster
  double hold_settle_s = 0.5;          // after the setpoint is idle
  double hold_window_s = 0.5;
  double length_m = 0.02;  // along s1
  double width_m = 0.004;  // along s2
  double spacing_m = 0.004;
  double speed_m_s = 0.01;
};

struct PhaseFigures {
  double d_error_rms_m = 0.0;         // against the controller's surface
  double d_tissue_error_rms_m = 0.0;  // against the tissue's exact mesh
  double alignment_rms_deg = 0.0;     // against the face-averaged tissue normal
  double max_torque_step_nm = 0.0;
  double mean_force_n = 0.0;  // along the face-averaged normal
  double path_m = 0.0;
  int cycles = 0;
};

struct ScanFigures {
  PhaseFigures hold, raster;
  int safety_events = 0;  // cycles with a safety state other than normal
  std::string error;      // a refused command, or empty
  bool ok() const { return error.empty(); }
};

ScanFigures holdAndRaster(ClosedLoopRig& rig, const ScanPlan& plan = {});

}  // namespace ius::procedure
