#pragma once
// B-mode images of the phantom for a linear probe, by the convolution model (REFERENCES,
// "Fast B-mode simulation"): IQ = PSF * (amplitude x scatterers), envelope |IQ|, then gain, TGC
// and log compression to 8 bits at the board's display size.
//
// - Scatterers are a complex circular-Gaussian field on a 80 um lattice fixed in the PHANTOM frame
//   (seeded hash of the lattice point: the sum of many sub-resolution scatterers), so the same
//   tissue gives the same speckle wherever the probe stands; each sample integrates the slice
//   thickness over four elevation layers. The PSF is the baseband (analytic-signal) Gaussian:
//   its envelope is the Hilbert envelope of exp(-x^2/2sx^2 - z^2/2sz^2) cos(4 pi f0 z / c),
//   and a scatterer's carrier phase is part of its random complex amplitude.
// - Along each line (from its element along probe_tcp z): the regions of the phantom's central
//   imaging plane (inclusions by exact ray intersection, the dome's surface by bisection, the
//   table), attenuation exp(-2 alpha f0 z) per region, specular echoes at impedance steps
//   (R = (Z2 - Z1)/(Z2 + Z1), with an incidence-angle factor), transmission (1 - R^2) past them
//   (a steel screw reflects ~93 % and attenuates the rest: a shadow), and each region's speed of
//   sound (depth on the screen is time x 1540 m/s / 2, so slower tissue looks deeper).
// - Coupling per line, 0..1 (the coupled fraction of the element): it scales what enters the
//   tissue; an uncoupled line keeps only electronic noise and the lens reverberation bands near
//   the face. couplingFromPhantom() derives it from the phantom's geometry (gel film
//   board.simulation.coupling_gap_m); contact/ derives it from the plant's contact surface.
// - Levels: gelatine speckle has unit rms envelope; a perfect reflector normal to the beam peaks
//   40 dB above it; white is kWhiteDb above it at gain 0; dynamic_range_db below white is black.
//
// render() does not allocate after the first call at a size; it is deterministic for (seed,
// pose, coupling, frame index) - the noise is redrawn per frame index.
#include <complex>
#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Geometry>

#include "board/board.hpp"
#include "ultrasound/phantom/phantom.hpp"
#include "ultrasound/us_frame.hpp"

namespace ius::ultrasound {

class BmodeSimulator {
 public:
  static constexpr double kWhiteDb = 30.0;           // white, above gelatine's speckle rms
  static constexpr double kReflectorDb = 40.0;       // a perfect normal reflector's peak
  static constexpr double kLatticeM = 8.0e-5;        // scatterer lattice pitch
  static constexpr double kElementHeightM = 4.0e-3;  // element size in elevation (coupling)
  static constexpr double kReferenceSpeed = 1540.0;  // the scanner's assumed speed of sound

  // Throws std::invalid_argument when the board has no ultrasound simulation section.
  BmodeSimulator(const board::Ultrasound& us, const Phantom& phantom);

  int lines() const { return lines_; }
  int samples() const { return samples_; }
  // Lateral position (probe_tcp x, m) of line i's element.
  double lineX(int line) const { return (line - 0.5 * (lines_ - 1)) * pitch_; }

  // Fraction of each line's element within the gel film of the tissue (lines() values).
  void couplingFromPhantom(const Eigen::Isometry3d& phantom_T_probe,
                           std::vector<double>& coupling) const;
  // One frame with the probe_tcp frame at phantom_T_probe; coupling has lines() values in
  // [0, 1] (empty: couplingFromPhantom). Fills image (display width x height, spacings).
  void render(const Eigen::Isometry3d& phantom_T_probe, std::span<const double> coupling,
              UsImage& image, std::uint64_t frame_index = 0);
  // The last frame's envelope after gain and TGC (linear, line-major: line * samples() + row).
  const std::vector<float>& envelope() const { return envelope_; }

 private:
  struct Boundary {
    double t = 0.0;
    int source = 0;  // inclusion index, or Phantom::kBody (top surface) / kSupport (z = 0)
  };
  void traceLine(int line, const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                 const Eigen::Vector3d& elevation, double coupling);
  void addEcho(int line, double depth, double amplitude);
  void convolve();
  void compress(UsImage& image, std::uint64_t frame_index);

  const Phantom& phantom_;
  board::UsProbe probe_;
  board::UsDisplay display_;
  board::UsSimulation sim_;
  int lines_ = 0;
  int samples_ = 0;
  double pitch_ = 0.0;                                // line spacing (m)
  double dz_ = 0.0;                                   // sample spacing in depth (m)
  std::vector<float> lateral_kernel_, axial_kernel_;  // L2-normalised together
  double echo_scale_ = 1.0;                           // delta amplitude for a unit-peak echo
  std::vector<std::complex<float>> table_;            // unit-variance circular Gaussian values
  std::vector<float> tgc_gain_;                       // per row, linear, with the gain
  std::vector<std::complex<float>> field_, scratch_;
  std::vector<float> envelope_;
  std::vector<Boundary> boundaries_;
  std::vector<double> coupling_;
};

}  // namespace ius::ultrasound
