#pragma once
// A tracked raster sweep over the phantom, simulated without the robot (benches and tests of the
// whole image chain: B-mode -> tracked frames -> 3D compounding -> inclusion scores). The probe
// stands on the phantom's top (probeOnSurface: axis along the smoothed surface normal, the face
// `press` into the undeformed surface, the array along phantom x), one pass per entry of
// pass_x_m, each pass from y_from_m to y_to_m in steps of step_m (boustrophedon: every other
// pass runs back). Each frame carries base_T_image = base_T_phantom * phantom_T_probe *
// probe_T_image (the board's calibration ultrasound.probe.image_to_probe) and its time at
// speed_m_s along the pass. Lines without full coupling (an element over a sulcus or off the
// dome) show no tissue, only black to the full depth: each frame is cropped to its widest run
// of fully coupled lines (the image region a PLUS clip rectangle would keep), and frames with
// fewer than min_coupled_lines are dropped. Compounded uncropped, those black lines draw dark
// wedges into the tissue along the tilted beams (under the grapes on this dome).
#include <vector>

#include "ultrasound/bmode/bmode_simulator.hpp"

namespace ius::ultrasound {

struct RasterSweepSpec {
  std::vector<double> pass_x_m{-0.013, 0.013};  // the passes' lateral positions (phantom x)
  double y_from_m = -0.040, y_to_m = 0.040;     // each pass along phantom y
  double step_m = 2.5e-4;                       // between frames
  double press_m = 0.003;                       // face below the undeformed surface
  double speed_m_s = 0.01;                      // for the timestamps
  int min_coupled_lines = 32;
};

// probe_T_image from the board's probe section (ultrasound.probe.image_to_probe).
Eigen::Isometry3d probeTImage(const board::UsProbe& probe);

std::vector<TrackedUsFrame> simulateRasterSweep(BmodeSimulator& simulator, const Phantom& phantom,
                                                const board::UsProbe& probe,
                                                const RasterSweepSpec& spec = {});

}  // namespace ius::ultrasound
