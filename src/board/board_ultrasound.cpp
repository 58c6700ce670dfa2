// The optional `ultrasound:` section (probe, display chain, simulator, confidence, image-guided
// contact, frame grabber) and the phantom file it names (`phantom: phantom.yaml`, resolved
// against the board folder, read by loadUsPhantom): the one description of the gelatine phantom
// that the plant's tissue, the B-mode simulator and the tests' ground truth share.
//
// Checked here: every field's range; names unique and references resolved; the probe
// calibration within 5 deg and 5 mm of the nominal image frame (a calibration that far off is a
// typo, not a measurement); the image-guided contact's force below the board's contact limit;
// inclusions apart from each other (bounding spheres, 1 mm gap) and inside the phantom's
// footprint above the table. Whether each inclusion lies below the folded dome surface needs the
// dome's geometry and is checked by ultrasound::Phantom, which names the same fields.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "board/board_error.hpp"
#include "board/board_sections.hpp"

namespace ius::board {

namespace {

// The nominal calibration: image x along the array (tcp x), image y into the tissue (tcp z),
// pixel (0, 0) on the first line at the face; image z = x cross y = -tcp y.
Offset nominalProbeTImage(const UsProbe& probe, const UsDisplay& display) {
  Offset offset;
  const double spacing_x = probe.aperture_m / display.width;
  offset.xyz = Vector3(-0.5 * (display.width - 1) * spacing_x, 0.0, 0.0);
  offset.rpy = Vector3(0.5 * std::numbers::pi, 0.0, 0.0);
  return offset;
}

void parseProbe(const YamlField& field, UsProbe& probe) {
  field.allowKeys(
      {"model", "aperture_m", "lines", "depth_m", "centre_frequency_hz", "image_to_probe"});
  if (auto f = field.find("model")) probe.model = f->text();
  probe.aperture_m = field.at("aperture_m").numberIn(0.005, 0.2);
  probe.lines = static_cast<int>(field.at("lines").integerIn(16, 1024));
  probe.depth_m = field.at("depth_m").numberIn(0.01, 0.3);
  probe.centre_frequency_hz = field.at("centre_frequency_hz").numberIn(1.0e6, 50.0e6);
}

void checkCalibration(const YamlField& field, const UsProbe& probe, const UsDisplay& display) {
  const Offset nominal = nominalProbeTImage(probe, display);
  const Eigen::Matrix3d given = rotationFromRpy(probe.probe_T_image.rpy);
  const Eigen::Matrix3d expected = rotationFromRpy(nominal.rpy);
  const double max_angle = 5.0 * std::numbers::pi / 180.0;
  const double angle_x = std::acos(std::clamp(given.col(0).dot(expected.col(0)), -1.0, 1.0));
  const double angle_y = std::acos(std::clamp(given.col(1).dot(expected.col(1)), -1.0, 1.0));
  std::ostringstream nominal_text;
  nominal_text << "[" << nominal.xyz.x() << ", 0, 0] rpy [" << nominal.rpy.x() << ", 0, 0]";
  if (angle_x > max_angle || angle_y > max_angle) {
    field.at("rpy").fail(
        "image x within 5 deg of probe_tcp x (along the array) and image y within 5 deg of "
        "probe_tcp z (into the tissue); the nominal is " +
        nominal_text.str());
  }
  if ((probe.probe_T_image.xyz - nominal.xyz).norm() > 0.005) {
    field.at("xyz").fail("the first line's face point within 5 mm of the nominal " +
                         nominal_text.str());
  }
}

void parseDisplay(const YamlField& field, UsDisplay& display) {
  field.allowKeys({"width", "height", "gain_db", "dynamic_range_db", "tgc_db"});
  display.width = static_cast<int>(field.at("width").integerIn(16, 4096));
  display.height = static_cast<int>(field.at("height").integerIn(16, 4096));
  if (auto f = field.find("gain_db")) display.gain_db = f->numberIn(-60.0, 60.0);
  if (auto f = field.find("dynamic_range_db")) display.dynamic_range_db = f->numberIn(20.0, 120.0);
  display.tgc_db.clear();
  if (auto f = field.find("tgc_db")) {
    for (const auto& value : f->sequence()) display.tgc_db.push_back(value.numberIn(-40.0, 80.0));
    if (display.tgc_db.size() < 2) f->fail("2 or more gains (dB) at evenly spaced depths");
  } else {
    display.tgc_db = {0.0, 0.0};
  }
}

void parseSimulation(const YamlField& field, UsSimulation& sim) {
  field.allowKeys({"seed", "psf_sigma_lateral_m", "psf_sigma_axial_m", "psf_sigma_elevation_m",
                   "noise_db", "coupling_gap_m", "reverberation_spacing_m"});
  if (auto f = field.find("seed")) sim.seed = static_cast<std::uint64_t>(f->integerIn(0, 1L << 62));
  if (auto f = field.find("psf_sigma_lateral_m")) sim.psf_sigma_lateral_m = f->numberIn(1e-5, 3e-3);
  if (auto f = field.find("psf_sigma_axial_m")) sim.psf_sigma_axial_m = f->numberIn(1e-5, 2e-3);
  if (auto f = field.find("psf_sigma_elevation_m"))
    sim.psf_sigma_elevation_m = f->numberIn(1e-5, 5e-3);
  if (auto f = field.find("noise_db")) sim.noise_db = f->numberIn(-120.0, 0.0);
  if (auto f = field.find("coupling_gap_m")) sim.coupling_gap_m = f->numberIn(0.0, 5e-3);
  if (auto f = field.find("reverberation_spacing_m"))
    sim.reverberation_spacing_m = f->numberIn(1e-4, 5e-3);
}

void parseConfidence(const YamlField& field, UsConfidence& c) {
  field.allowKeys(
      {"alpha", "beta", "gamma", "downsample", "tolerance", "max_iterations", "central_fraction"});
  if (auto f = field.find("alpha")) c.alpha = f->numberIn(0.0, 20.0);
  if (auto f = field.find("beta")) c.beta = f->numberIn(0.0, 1000.0);
  if (auto f = field.find("gamma")) c.gamma = f->numberIn(0.0, 1.0);
  if (auto f = field.find("downsample")) c.downsample = static_cast<int>(f->integerIn(1, 8));
  if (auto f = field.find("tolerance")) c.tolerance = f->numberIn(1e-10, 0.1);
  if (auto f = field.find("max_iterations"))
    c.max_iterations = static_cast<int>(f->integerIn(1, 100000));
  if (auto f = field.find("central_fraction")) c.central_fraction = f->numberIn(0.05, 1.0);
}

void parseContact(const YamlField& field, const Limits& limits, UsContact& c) {
  field.allowKeys(
      {"confidence_threshold", "step_m", "frame_period_s", "max_depth_m", "force_max_n"});
  if (auto f = field.find("confidence_threshold")) c.confidence_threshold = f->numberIn(0.01, 0.99);
  if (auto f = field.find("step_m")) c.step_m = f->numberIn(1e-6, 2e-3);
  if (auto f = field.find("frame_period_s")) c.frame_period_s = f->numberIn(1e-3, 1.0);
  if (auto f = field.find("max_depth_m")) c.max_depth_m = f->numberIn(1e-4, 0.03);
  if (auto f = field.find("force_max_n")) {
    c.force_max_n = f->positive();
    if (!(c.force_max_n < limits.force.contact_limit_n)) {
      std::ostringstream expected;
      expected << "a force below limits.force.contact_limit_n (" << limits.force.contact_limit_n
               << " N)";
      f->fail(expected.str());
    }
  }
}

void parseGrabber(const YamlField& field, UsGrabber& g) {
  field.allowKeys({"device", "width", "height", "pixel_format", "fps", "crop", "spacing_m"});
  g.device = field.at("device").text();
  g.width = static_cast<int>(field.at("width").integerIn(16, 8192));
  g.height = static_cast<int>(field.at("height").integerIn(16, 8192));
  if (auto f = field.find("pixel_format")) g.pixel_format = f->oneOf({"YUYV", "MJPG"});
  if (auto f = field.find("fps")) g.fps = static_cast<int>(f->integerIn(1, 240));
  const YamlField crop = field.at("crop");
  crop.allowKeys({"x", "y", "width", "height"});
  g.crop_x = static_cast<int>(crop.at("x").integerIn(0, g.width - 1));
  g.crop_y = static_cast<int>(crop.at("y").integerIn(0, g.height - 1));
  g.crop_width = static_cast<int>(crop.at("width").integerIn(1, g.width - g.crop_x));
  g.crop_height = static_cast<int>(crop.at("height").integerIn(1, g.height - g.crop_y));
  const YamlField spacing = field.at("spacing_m");
  const Eigen::Vector2d s = spacing.vector<2>();
  if (!(s.x() > 1e-6 && s.x() < 1e-2 && s.y() > 1e-6 && s.y() < 1e-2)) {
    spacing.fail("two pixel spacings [x, y] between 1e-6 and 1e-2 m");
  }
  g.spacing_x_m = s.x();
  g.spacing_y_m = s.y();
}

UsMaterial parseMaterial(const YamlField& field) {
  field.allowKeys(
      {"name", "echogenicity", "attenuation_db_per_cm_mhz", "speed_of_sound_m_s", "density_kg_m3"});
  UsMaterial m;
  m.name = field.at("name").text();
  m.echogenicity = field.at("echogenicity").numberIn(0.0, 100.0);
  m.attenuation_db_per_cm_mhz = field.at("attenuation_db_per_cm_mhz").numberIn(0.0, 100.0);
  m.speed_of_sound_m_s = field.at("speed_of_sound_m_s").numberIn(100.0, 10000.0);
  m.density_kg_m3 = field.at("density_kg_m3").numberIn(0.5, 25000.0);
  return m;
}

int materialIndex(const YamlField& field, const std::vector<UsMaterial>& materials) {
  const std::string name = field.text();
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<int>(i);
  }
  field.fail("the name of a material in 'materials'");
}

UsInclusion parseInclusion(const YamlField& field, const std::vector<UsMaterial>& materials) {
  field.allowKeys({"name", "kind", "material", "shape", "centre_m", "rpy", "semi_axes_m",
                   "radius_m", "length_m"});
  UsInclusion inc;
  inc.name = field.at("name").text();
  inc.kind = field.at("kind").oneOf({"olive", "grape", "blueberry", "screw"});
  inc.material = materialIndex(field.at("material"), materials);
  inc.pose.xyz = field.at("centre_m").vector<3>();
  if (auto f = field.find("rpy")) inc.pose.rpy = f->vector<3>();
  const std::string shape = field.at("shape").oneOf({"ellipsoid", "cylinder"});
  if (shape == "ellipsoid") {
    inc.shape = UsShape::kEllipsoid;
    const YamlField axes = field.at("semi_axes_m");
    inc.semi_axes_m = axes.vector<3>();
    if (!(inc.semi_axes_m.minCoeff() >= 5e-4 && inc.semi_axes_m.maxCoeff() <= 0.05)) {
      axes.fail("three semi-axes between 0.5 mm and 50 mm");
    }
  } else {
    inc.shape = UsShape::kCylinder;
    inc.radius_m = field.at("radius_m").numberIn(2e-4, 0.05);
    inc.length_m = field.at("length_m").numberIn(5e-4, 0.1);
  }
  return inc;
}

double boundingRadius(const UsInclusion& inc) {
  if (inc.shape == UsShape::kEllipsoid) return inc.semi_axes_m.maxCoeff();
  return std::hypot(inc.radius_m, 0.5 * inc.length_m);
}

void parsePhantomFile(const std::filesystem::path& file, UsPhantom& phantom) {
  YAML::Node document;
  try {
    document = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw BoardError(file.string() + ": cannot be read (expected the phantom file that " +
                     "ultrasound.phantom names)");
  } catch (const YAML::Exception& error) {
    throw BoardError(file.string() + ": not valid YAML: " + error.what());
  }
  rejectDuplicateKeys(document, file.string(), "");
  const YamlField root(document, file.string(), "");
  root.allowKeys(
      {"name", "description", "base_T_phantom", "body", "support", "materials", "inclusions"});
  phantom.file = file;
  phantom.name = root.at("name").text();
  phantom.base_T_phantom = parseOffset(root.at("base_T_phantom"));
  const YamlField materials = root.at("materials");
  std::set<std::string> names;
  for (const auto& item : materials.sequence()) {
    phantom.materials.push_back(parseMaterial(item));
    if (!names.insert(phantom.materials.back().name).second) {
      item.at("name").fail("a material name not used before");
    }
  }
  if (phantom.materials.empty()) materials.fail("at least one material");

  const YamlField body = root.at("body");
  body.allowKeys({"shape", "material", "length_m", "width_m", "height_m", "cap_cut",
                  "sulcus_depth_m", "gyrus_wavelength_m", "fold_warp", "rim_taper", "seed"});
  phantom.body = body.at("shape").oneOf({"brain_dome", "slab"}) == std::string("slab")
                     ? UsBody::kSlab
                     : UsBody::kBrainDome;
  phantom.body_material = materialIndex(body.at("material"), phantom.materials);
  if (auto f = body.find("length_m")) phantom.length_m = f->numberIn(0.02, 1.0);
  if (auto f = body.find("width_m")) phantom.width_m = f->numberIn(0.02, 1.0);
  if (auto f = body.find("height_m")) phantom.height_m = f->numberIn(0.005, 0.3);
  if (auto f = body.find("cap_cut")) phantom.cap_cut = f->numberIn(0.0, 0.95);
  if (auto f = body.find("sulcus_depth_m")) phantom.sulcus_depth_m = f->numberIn(0.0, 0.02);
  if (auto f = body.find("gyrus_wavelength_m")) phantom.gyrus_wavelength_m = f->numberIn(1e-3, 0.2);
  if (auto f = body.find("fold_warp")) phantom.fold_warp = f->numberIn(0.0, 10.0);
  if (auto f = body.find("rim_taper")) phantom.rim_taper = f->numberIn(0.01, 1.0);
  if (auto f = body.find("seed"))
    phantom.dome_seed = static_cast<std::uint64_t>(f->integerIn(0, 1L << 62));
  phantom.support_material = materialIndex(root.at("support"), phantom.materials);

  std::set<std::string> inclusion_names;
  if (auto inclusions = root.find("inclusions")) {
    const std::vector<YamlField> items = inclusions->sequence();
    for (const auto& item : items) {
      phantom.inclusions.push_back(parseInclusion(item, phantom.materials));
      const UsInclusion& inc = phantom.inclusions.back();
      if (!inclusion_names.insert(inc.name).second) {
        item.at("name").fail("an inclusion name not used before");
      }
      // Inside the footprint and above the table; below the surface is Phantom's check.
      const double r = boundingRadius(inc);
      const Vector3& c = inc.pose.xyz;
      const bool inside = phantom.body == UsBody::kSlab
                              ? c.z() - r > 0.0 && c.z() + r < phantom.height_m
                              : std::hypot(c.x() / (0.5 * phantom.length_m - r),
                                           c.y() / (0.5 * phantom.width_m - r)) < 1.0 &&
                                    c.z() - r > 0.0 && c.z() + r < phantom.height_m;
      if (!inside) {
        item.at("centre_m")
            .fail("a centre that keeps the inclusion (bounding radius " + std::to_string(r) +
                  " m) inside the body and above z = 0");
      }
    }
    for (std::size_t i = 0; i < phantom.inclusions.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        const UsInclusion& a = phantom.inclusions[i];
        const UsInclusion& b = phantom.inclusions[j];
        if ((a.pose.xyz - b.pose.xyz).norm() < boundingRadius(a) + boundingRadius(b) + 1e-3) {
          items[i]
              .at("centre_m")
              .fail("an inclusion at least 1 mm clear of '" + b.name + "' (bounding spheres)");
        }
      }
    }
  }
}

}  // namespace

UsPhantom loadUsPhantom(const std::filesystem::path& file) {
  UsPhantom phantom;
  parsePhantomFile(file, phantom);
  return phantom;
}

void parseUltrasound(const YamlField& field, Board& board) {
  field.allowKeys(
      {"source", "probe", "display", "simulation", "phantom", "confidence", "contact", "grabber"});
  Ultrasound& us = board.ultrasound.emplace();
  us.source = field.at("source").oneOf({"sim", "v4l2"});
  const YamlField probe = field.at("probe");
  parseProbe(probe, us.probe);
  parseDisplay(field.at("display"), us.display);
  us.probe.probe_T_image = nominalProbeTImage(us.probe, us.display);
  if (auto f = probe.find("image_to_probe")) {
    us.probe.probe_T_image = parseOffset(*f);
    checkCalibration(*f, us.probe, us.display);
  }
  if (auto f = field.find("simulation")) parseSimulation(*f, us.simulation.emplace());
  if (auto f = field.find("phantom")) {
    us.phantom_file = f->text();
    if (us.phantom_file.is_relative()) us.phantom_file = board.directory / us.phantom_file;
  }
  if (auto f = field.find("confidence")) parseConfidence(*f, us.confidence);
  if (auto f = field.find("contact")) parseContact(*f, board.limits, us.contact);
  if (auto f = field.find("grabber")) parseGrabber(*f, us.grabber.emplace());
  if (us.source == "sim" && (!us.simulation || us.phantom_file.empty())) {
    field.at("source").fail("'simulation' and 'phantom' entries for the simulated source");
  }
  if (us.source == "v4l2" && !us.grabber) {
    field.at("source").fail("a 'grabber' entry for the v4l2 source");
  }
}

}  // namespace ius::board
