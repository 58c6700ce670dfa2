#include "ultrasound/contact/contact_measure.hpp"

#include <cmath>

namespace ius::ultrasound {

double centralEchoFraction(const UsImage& image, double central_fraction, int first_row) {
  ScanLineOptions mask;
  mask.normalisation = ScanLineNormalisation::kEchoMask;
  mask.first_row = first_row;
  const double ce =
      centralScanLineCrossEntropy(scanLineCrossEntropy(image, mask), central_fraction);
  return 1.0 - ce / -std::log(1e-9);
}

}  // namespace ius::ultrasound
