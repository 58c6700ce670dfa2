#pragma once
// How well a compounded volume shows the phantom's inclusions: segment what stands out of the
// background (echogenic inclusions bright, hypoechoic ones such as grapes dark), match each
// true inclusion to a segmented component, and score centroid and overlap.
//
// Segmentation: a box mean of (2 r + 1)^3 over the known voxels (speckle averages out); the
// background's median and robust sigma (1.4826 MAD) over the known voxels; bright voxels above
// Otsu's threshold or median + bright_sigmas sigma, dark voxels below median - dark_sigmas sigma
// (dark_sigmas = 0: none); 6-connected components of each class apart, each trimmed to the
// voxels beyond half its median contrast over the background (where a blurred edge lies), those
// below min_component_voxels then dropped.
// Ground truth: the callback gives, for a point in the base frame, the inclusion index (0, 1,
// ...) whose inside it is, or -1; it is asked once at every voxel centre. Each true inclusion is
// matched to the component (of either class) that overlaps its mask most; Dice = 2 |C and M| /
// (|C| + |M|), and the centroid error is between the component's and the mask's voxel centroids
// (the mask over the whole grid: an inclusion the sweep only half covered scores that way, and
// observed_fraction says so).
//
//   const Eigen::Isometry3d phantom_T_base = phantom.baseTPhantom().inverse();
//   const auto truth = [&](const Eigen::Vector3d& p) {
//     return phantom.inclusionAt(phantom_T_base * p);
//   };
//   const InclusionReport report = evaluateInclusions(volume, truth);
//   report.centroidErrorMax(8e-3);  // us_inclusion_centroid_error_mm_max, inclusions > 8 mm
//   report.diceMin(8e-3);           // us_inclusion_dice_min over the same
#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <vector>

#include "ultrasound/compounding/volume_compounder.hpp"

namespace ius::ultrasound {

enum class ThresholdMethod { kOtsu, kBackgroundSigma };

struct SegmentationOptions {
  // Defaults from a raster sweep of the sim board's dome (0.3 mm voxels): the smoothed
  // background's sigma is then ~1.5 grey levels, olives and blueberries stand 10-25 above it.
  // Otsu's threshold suits bright inclusions in a plain background only: with dark regions
  // (grapes, shadows) in the histogram it splits dark from the rest.
  ThresholdMethod method = ThresholdMethod::kBackgroundSigma;  // for the bright class
  double bright_sigmas = 3.0;                                  // kBackgroundSigma only
  double dark_sigmas = 6.0;                                    // 0: no dark class
  int smoothing_radius_voxels = 2;                             // 0: no smoothing
  std::size_t min_component_voxels = 27;
  // Trim each component to its voxels beyond half its contrast over the background.
  bool refine_at_half_contrast = true;
};

struct InclusionScore {
  int inclusion = -1;
  std::size_t true_voxels = 0;       // mask voxels inside the grid
  std::size_t segmented_voxels = 0;  // of the matched component (0: none found)
  std::size_t overlap_voxels = 0;
  double equivalent_diameter_m = 0.0;  // of a sphere with the mask's volume
  double observed_fraction = 0.0;      // mask voxels that are known in the volume
  Eigen::Vector3d true_centroid_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d segmented_centroid_m = Eigen::Vector3d::Zero();
  double centroid_error_m = 0.0;  // infinity when not found
  double dice = 0.0;
  bool found = false;
  bool dark = false;  // matched to a dark (hypoechoic) component
};

struct InclusionReport {
  double bright_threshold = 0.0;  // on the smoothed values: above is bright
  double dark_threshold = 0.0;    // below is dark (-1 without a dark class)
  double background_median = 0.0, background_sigma = 0.0;
  std::size_t component_count = 0;         // kept, both classes
  std::vector<InclusionScore> inclusions;  // by inclusion index; absent indices have 0 voxels

  // Over the inclusions with equivalent diameter above min_diameter_m (0 when there are none).
  double centroidErrorMax(double min_diameter_m) const;
  double diceMin(double min_diameter_m) const;
};

InclusionReport evaluateInclusions(const CompoundedVolume& volume,
                                   const std::function<int(const Eigen::Vector3d&)>& ground_truth,
                                   const SegmentationOptions& options = {});

// Otsu's threshold of a 256-bin histogram: values above it are the bright class.
double otsuThreshold(const std::vector<double>& histogram);

}  // namespace ius::ultrasound
