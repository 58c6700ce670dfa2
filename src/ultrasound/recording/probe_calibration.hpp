#pragma once
// The probe calibration probe_T_image: where the image frame (src/ultrasound/us_frame.hpp, PLUS
// "MF": x along the aperture, y into the tissue, pixel (0, 0) at the origin) sits in the
// probe_tcp frame (origin at the centre of the transducer face, z out of the face, x along the
// array, boards/*/board.yaml). The default is the ideal mounting: the image's first row on the
// face, its columns centred on the aperture, y = tcp z, so z_image = x cross y = -tcp y.
#include <Eigen/Geometry>
#include <stdexcept>
#include <string_view>

#include "board/board.hpp"

namespace ius::ultrasound {

struct ProbeCalibrationError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The ideal probe_T_image for an image of `width` columns at `spacing_x_m` lateral pitch.
Eigen::Isometry3d defaultProbeTImage(int width, double spacing_x_m);

// Throws ProbeCalibrationError naming `field` and the value when the calibration is not a rigid
// transform or puts the image origin more than 0.2 m from the probe face centre.
void checkProbeTImage(const Eigen::Isometry3d& probe_T_image, std::string_view field);

// The board's calibration (ultrasound.probe.image_to_probe), checked as above.
Eigen::Isometry3d probeTImageFromBoard(const board::UsProbe& probe);

}  // namespace ius::ultrasound
