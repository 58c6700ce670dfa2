#pragma once
// The paper's scan-line contact measure (REFERENCES, "drafted in the paper, not used in its
// experiment"): per scan line, with its intensities normalised to [0, 1] as y_hat and the
// all-ones line as the reference,
//   CE_sl = -(1/depth) sum_i [ y_hat_i log(1 + e) + (1 - y_hat_i) log(e) ],  e = 1e-9,
// i.e. 20.7 x mean(1 - y_hat): dark lines score high; contact is good when the mean over the
// central lines is below 0.5 (the paper's threshold). Taken literally that needs a mean
// normalised intensity above 0.976, so the normalisation decides whether it is usable:
//   kLineMaximum  y_hat = I / max(line): speckle alone scores ~10, far above 0.5;
//   kEchoMask     y_hat = 1 where the line, averaged over `window` rows, exceeds `threshold`
//                 (8-bit), else 0: coupled tissue scores near 0, a line without echo ~20.
// Cheap (one pass over the image): the baseline beside the confidence map.
#include <vector>

#include "ultrasound/us_frame.hpp"

namespace ius::ultrasound {

enum class ScanLineNormalisation { kLineMaximum, kEchoMask };

struct ScanLineOptions {
  ScanLineNormalisation normalisation = ScanLineNormalisation::kEchoMask;
  int window = 9;      // rows averaged before the mask threshold
  int threshold = 24;  // 8-bit level of "echo" after averaging
  int first_row = 0;   // rows above are skipped (e.g. the lens reverberation)
};

// CE_sl of every column of the image.
std::vector<double> scanLineCrossEntropy(const UsImage& image, const ScanLineOptions& options);
// Mean CE_sl over the central fraction of the columns.
double centralScanLineCrossEntropy(const std::vector<double>& per_line, double central_fraction);

}  // namespace ius::ultrasound
