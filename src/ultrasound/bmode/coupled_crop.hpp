#pragma once
// A simulated frame cropped to the lines that image tissue: lines without full coupling (an
// element over a sulcus, off the dome, or lifted) show no tissue, only black to the full depth,
// and compounded they would draw dark wedges into the volume along the tilted beams. The crop
// keeps the widest run of fully coupled lines (the image region a PLUS clip rectangle would
// keep) and moves the image frame to its first column.
#include <vector>

#include "ultrasound/bmode/bmode_simulator.hpp"

namespace ius::ultrasound {

struct LineRun {
  int first = 0;
  int count = 0;
};

// The widest run of lines with coupling >= 1 (count 0 when none).
LineRun widestCoupledRun(const std::vector<double>& coupling);

// frame.image becomes the columns of `image` that show lines [run.first, run.first + run.count),
// and frame.base_T_image (set to the uncropped image's pose before the call) moves to the first
// of them (image x is along the aperture).
void cropToLines(const UsImage& image, const BmodeSimulator& simulator, const LineRun& run,
                 TrackedUsFrame& frame);

}  // namespace ius::ultrasound
