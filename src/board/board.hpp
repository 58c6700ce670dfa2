#pragma once
// A board is the data that describes one hardware set-up (or the simulated one): the robot, its
// buses and nodes, sensors, rates, CPU placement, gains and safety limits. Every process reads it
// at start-up; nothing in src/ branches on which board it is.
#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ius::board {

inline constexpr int kArmDof = 7;
using Vector3 = Eigen::Vector3d;
using Vector6 = Eigen::Matrix<double, 6, 1>;
using JointArray = Eigen::Matrix<double, kArmDof, 1>;

// A rigid offset: translation (m) and roll-pitch-yaw (rad, URDF convention).
struct Offset {
  Vector3 xyz = Vector3::Zero();
  Vector3 rpy = Vector3::Zero();
};

// Rotation from URDF roll-pitch-yaw (fixed axes X, then Y, then Z): Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Matrix3d rotationFromRpy(const Vector3& rpy);

// A rigid body attached to the flange (probe, camera, F/T sensor, clamp).
struct Payload {
  std::string name;
  double mass_kg = 0.0;
  Vector3 com_m = Vector3::Zero();  // in the flange frame
  // Inertia about the CoM in flange axes: ixx iyy izz ixy ixz iyz (kg m^2).
  Vector6 inertia = Vector6::Zero();
  // Mounted on the F/T sensor's tool side (the probe): its weight is in every F/T reading.
  bool on_ft_sensor = false;
};

struct ToolFrame {
  std::string name;
  Offset on_flange;
};

struct Robot {
  std::filesystem::path urdf;  // absolute, resolved against the board folder
  std::string base_link;
  std::string flange_link;
  Vector3 gravity = Vector3(0.0, 0.0, -9.81);
  std::vector<ToolFrame> frames;  // at least probe_tcp and camera
  std::vector<Payload> payloads;
};

struct Control {
  double rate_hz = 1000.0;
  int rt_cpu = 0;
  int rt_priority = 80;
};

// How the orientation stiffness reaches the joints (see controller.hpp).
enum class OrientationJacobian { kDecoupled, kExact };

struct SurfaceGains {
  // rho = (s1, s2, d, eps_x, eps_y, eps_z): N/m for the first three, Nm/rad for the rest.
  Vector6 stiffness = Vector6::Zero();
  double damping_ratio = 0.7;
  OrientationJacobian orientation_jacobian = OrientationJacobian::kDecoupled;
};

struct JointGains {
  JointArray stiffness = JointArray::Zero();  // Nm/rad
  double damping_ratio = 0.7;
};

struct NullspaceGains {
  double stiffness = 0.0;  // Nm/rad
  double damping = 0.0;    // Nm s/rad
  JointArray posture = JointArray::Zero();
};

struct GazFriction {  // tau_f = phi1/(1+exp(-phi2(qdot+phi3))) - phi1/(1+exp(-phi2 phi3))
  JointArray phi1 = JointArray::Zero();  // Nm
  JointArray phi2 = JointArray::Zero();  // s/rad
  JointArray phi3 = JointArray::Zero();  // rad/s
};

// Feed-forward of the identified joint friction (tau += fraction * tau_f(qdot measured)): a
// torque-controlled arm without it lags by friction / stiffness (~1 Nm / 30 Nm/rad on a wrist).
struct FrictionCompensation {
  double fraction = 0.0;  // 0 (off) .. 1 (the full identified model)
  GazFriction model;
};

struct Gains {
  SurfaceGains surface;
  JointGains joint;
  NullspaceGains nullspace;
  JointArray gravity_comp_damping = JointArray::Zero();  // Nm s/rad
  FrictionCompensation friction_compensation;
};

struct JointLimits {
  JointArray position_min = JointArray::Zero();
  JointArray position_max = JointArray::Zero();
  JointArray velocity_max = JointArray::Zero();
  JointArray torque_max = JointArray::Zero();
  JointArray braking_decel = JointArray::Zero();  // rad/s^2, for braking distance
  double torque_rate_max_nm_per_s = 1000.0;
};

struct ForceLimits {
  double contact_warn_n = 2.0;
  double contact_limit_n = 3.0;
  double total_limit_n = 5.0;
};

struct Plane {
  Vector3 point = Vector3::Zero();
  Vector3 normal = Vector3::UnitZ();  // unit, pointing into the allowed side
};

struct InputAges {  // seconds
  double joints = 0.003;
  double ft = 0.005;
  double mesh = 1.0e9;  // a mesh does not go stale by default
  double command = 0.5;
};

// Speed and separation near the tissue: probe_speed_max_m_s holds wherever the probe tip or the
// camera is within clearance_m of the tissue box; farther out the probe may move at the
// free-space speed (at most ISO 10218-1's reduced speed, 0.25 m/s). The board checks that a
// category-1 stop started at the clearance's edge at the free-space speed ends outside the box:
// clearance_m >= probe_speed_max_m_s x stop1_duration_s. Absent from a board: one limit
// everywhere.
struct FreeSpaceSpeed {
  bool enabled = false;
  double probe_speed_max_m_s = 0.0;
  Vector3 tissue_min = Vector3::Zero();  // the box that holds the tissue, base frame
  Vector3 tissue_max = Vector3::Zero();
  double clearance_m = 0.0;
};

struct Limits {
  JointLimits joints;
  ForceLimits force;
  double probe_speed_max_m_s = 0.05;  // the probe near the tissue (all of the space without
                                      // free_space)
  FreeSpaceSpeed free_space;
  Vector3 workspace_min = Vector3::Zero();
  Vector3 workspace_max = Vector3::Zero();
  Plane keep_out;  // the table; the probe stays on the normal's side by keep_out_margin_m
  double keep_out_margin_m = 0.01;
  double penetration_max_m = 0.01;
  double orientation_max_rad = 0.35;
  InputAges input_age_s;
  int overrun_cycles_max = 3;        // consecutive overruns before a stop
  double retreat_distance_m = 0.01;  // reflex retreat along the normal
  double stop1_duration_s = 0.3;     // category-1 stop: damping, then torque off
};

enum class BusDriver { kVirtual, kSocketCan };

struct Bus {
  std::string name;
  BusDriver driver = BusDriver::kVirtual;
  std::string interface;  // virtual bus name, or SocketCAN ifname
  std::uint32_t bitrate = 1000000;
  bool fd = false;
  std::uint32_t data_bitrate = 0;  // CAN FD data phase; 0 when fd is false
};

struct Drive {
  std::string joint;  // URDF joint name
  std::string bus;
  int node_id = 0;
  double gear_ratio = 1.0;
  double encoder_counts_per_rev = 0.0;  // motor-side counts per motor revolution
  double rated_torque_mnm = 0.0;        // 0x6076, motor side
  int direction = 1;                    // +1 or -1: drive sign relative to the URDF axis
  std::uint32_t vendor_id = 0;          // the identity 0x1018:01 the node must report
  std::uint32_t product_code = 0;       // 0x1018:02
};

struct ForceTorqueSensor {
  std::string model;  // "ati_netft_can"
  std::string bus;
  std::uint32_t base_id = 0;
  double counts_per_force = 1.0;   // counts per N
  double counts_per_torque = 1.0;  // counts per Nm
  double force_range_n = 0.0;
  double torque_range_nm = 0.0;
  Offset on_flange;  // sensor frame: robot.frames["ft_sensor"]
  double rate_hz = 1000.0;
};

struct Camera {
  std::string source;  // "sim", "v4l2", "recording"
  std::string color_device;
  std::string depth_device;
  int width = 640;
  int height = 480;
  double fx = 0, fy = 0, cx = 0, cy = 0;  // depth intrinsics (px); colour is registered to depth
  double depth_unit_m = 0.001;
  double min_range_m = 0.1;
  double max_range_m = 2.0;
  // OpenCV's 5-parameter distortion model (k1, k2, p1, p2, k3) of the depth (and registered
  // colour) image; optional `distortion:`, zero = an ideal pinhole.
  std::array<double, 5> distortion{0, 0, 0, 0, 0};
};

// ArUco detector settings (optional `markers.detector:`); defaults suit a D435 at 0.3-0.6 m.
struct MarkerDetector {
  std::string corner_refinement = "subpix";  // "none", "subpix", "contour"
  int refinement_window_px = 4;
  int adaptive_window_min_px = 3;
  int adaptive_window_max_px = 23;
  int adaptive_window_step_px = 10;
  double min_marker_perimeter_rate = 0.03;  // of the image's larger side
  double max_corner_residual_m = 0.0015;    // plane fit: bound on any depth-based corner
  int min_depth_pixels = 50;                // below this a marker falls back to its PnP pose
};

struct Markers {
  std::string dictionary;  // an OpenCV aruco dictionary name, e.g. DICT_4X4_50
  double size_m = 0.0;
  std::vector<int> ids;  // the markers the board names (3 or more, distinct)
  MarkerDetector detector;
};

// The simulated plant (src/sim/plant): what MuJoCo adds to the bare URDF. Parsed from the
// optional `plant:` section (board_plant.cpp).

struct SensorNoise {  // standard deviations of white Gaussian noise on each reading
  double joint_position_rad = 0.0;
  double joint_velocity_rad_s = 0.0;
  double force_n = 0.0;
  double torque_nm = 0.0;
};

// Winkler foundation over a grid of samples on the probe face (face centre = probe_tcp origin,
// face in the tcp x-y plane). Per sample: k * area * depth + c * area * depth_rate, normal to the
// undeformed surface, plus regularised Coulomb friction in the tangent plane.
struct TissueContact {
  double winkler_modulus_n_per_m3 = 6.25e5;  // 300 N/m over a 12 x 40 mm face (10 wt% gelatine)
  double damping_n_s_per_m3 = 6.25e3;        // 3 N s/m over the full face
  double friction_coefficient = 0.1;         // gel-lubricated probe on gelatine
  double friction_slip_speed_m_s = 1.0e-3;   // below this, friction grows linearly with speed
  double face_length_m = 0.040;              // along the probe_tcp x axis
  double face_width_m = 0.012;               // along the probe_tcp y axis
  int samples_length = 20;
  int samples_width = 6;
};

struct PlantConfig {
  double timestep_s = 0.0005;  // MuJoCo step; a control period is a whole number of these
  std::uint64_t seed = 1;      // sensor-noise seed
  GazFriction friction;
  SensorNoise noise;
  TissueContact tissue;
};

// How a mesh becomes the scanning surface, and how fast rho_d may move. Optional section.
struct MotionLimit {
  double velocity = 0.0, acceleration = 0.0, jerk = 0.0;
};

struct Scan {
  // Gaussian sigma (m) of the orientation normals: about half the probe face's width.
  double orientation_smoothing_m = 0.006;
  // The chart: full ARAP weight within this radius (m) of the origin (the procedure's scan
  // centre); s1 is this direction projected on the tangent plane there.
  double chart_focus_radius_m = 0.04;
  Vector3 chart_s1_direction = Vector3::UnitX();
  // Mesh preparation at ingest (issue 14): vertices closer than weld_tolerance_m are one (an
  // unwelded STL becomes a surface); the scan region is the part within region_radius_m of the
  // chart origin whose normals are within region_max_angle_deg of its facing direction (a
  // closed or multi-sheet mesh is cut to it); a mesh whose mean edge is over smooth_max_edge_m
  // is Loop-subdivided until it is not (0: never).
  double weld_tolerance_m = 1e-5;
  double region_radius_m = 0.15;
  double region_max_angle_deg = 90.0;
  double smooth_max_edge_m = 0.003;
  // > 0: the controller scans the envelope a probe face rests on (folds narrower than twice this
  // bridged, Gaussian-smoothed over envelope_smoothing_m, on a grid of envelope_spacing_m)
  // instead of the exact mesh; for real, deeply folded cortex. 0: the exact (subdivided) mesh.
  double envelope_bridge_radius_m = 0.0;
  double envelope_spacing_m = 0.001;
  double envelope_smoothing_m = 0.0015;
  // > 0 (both): the orientation field is the tissue's normal averaged over a probe face of
  // orientation_face_length_m x orientation_face_width_m (its array axis along
  // orientation_face_length_direction at the chart origin, base frame; the face
  // orientation_face_depth_m into the surface, for `resting`), computed at ingest
  // (control/surface/orientation_field.hpp). 0 (the default): the Gaussian above alone.
  double orientation_face_length_m = 0.0;
  double orientation_face_width_m = 0.0;
  Vector3 orientation_face_length_direction = Vector3::UnitX();
  double orientation_face_depth_m = 0.001;
  // orientation_face_model: `area` (the default: the surface's normals averaged over the face's
  // rectangle, milliseconds) or `resting` (the tissue's closest points to a face resting on it,
  // seconds; over folds narrower than the face it touches the crowns).
  bool orientation_face_resting = false;
  // Setpoint generator limits per channel: (s1, s2) in m/s..., d in m/s..., psi in rad/s...
  MotionLimit tangent{0.01, 0.05, 0.5};
  MotionLimit normal{0.005, 0.02, 0.2};
  MotionLimit rotation{0.5, 1.0, 10.0};
  // The procedure's scan (`ius run`): the region on the chart ("rect:S1MIN,S2MIN,S1MAX,S2MAX" or
  // "poly:S1,S2;...", metres, parsed by scan_plan::parseChartRegion), the pattern over it, its
  // speed, and the heights the probe approaches at and retracts to.
  struct Pattern {
    std::string region = "rect:-0.03,-0.04,0.03,0.04";
    std::string kind = "coverage";  // coverage | raster
    double overlap = 0.2;
    double speed_m_s = 0.01;
    double approach_height_m = 0.004;
    double retract_height_m = 0.02;
    // Past the depth image-guided contact chose, the scan presses this much deeper: the image
    // threshold is met at first coupling, and the perceived surface is only good to a fraction
    // of a millimetre, so without a margin the probe lifts off over the scan.
    double press_m = 0.0015;
  } pattern;
};

// Ultrasound (board_ultrasound.cpp, optional `ultrasound:` section): the probe, the image, the
// display chain, the simulator and its phantom file, confidence, image-guided contact and the
// frame grabber of a real machine.
struct UsProbe {
  std::string model;
  double aperture_m = 0.038;  // lateral extent of the array (GE 12L-RS: about 38 mm)
  int lines = 128;            // scan lines, evenly spaced over the aperture
  double depth_m = 0.05;      // imaging depth
  double centre_frequency_hz = 10.0e6;
  // The probe calibration: the image frame (us_frame.hpp) in the probe_tcp frame. Absent: the
  // nominal one (image x along tcp x, image y along tcp z, pixel (0,0) at the face's first line).
  Offset probe_T_image;
};

struct UsDisplay {
  int width = 128;   // output columns (resampled from the lines when they differ)
  int height = 512;  // output rows over depth_m
  double gain_db = 0.0;
  double dynamic_range_db = 60.0;  // log compression: this many dB below white is black
  std::vector<double> tgc_db;      // gain at evenly spaced depths from 0 to depth_m (>= 2)
};

struct UsSimulation {                       // the convolution simulator (src/ultrasound/bmode)
  std::uint64_t seed = 1;                   // scatterer field (fixed in the phantom) and noise
  double psf_sigma_lateral_m = 1.5e-4;      // Gaussian PSF, 1 sigma, along the array
  double psf_sigma_axial_m = 8.0e-5;        // along the beam (pulse envelope)
  double psf_sigma_elevation_m = 5.0e-4;    // slice thickness
  double noise_db = -60.0;                  // electronic noise rms relative to gelatine speckle
  double coupling_gap_m = 5.0e-4;           // an element couples within this gel film of the tissue
  double reverberation_spacing_m = 7.0e-4;  // lens reverberation bands below the face
};

struct UsMaterial {
  std::string name;
  double echogenicity = 1.0;  // backscatter intensity relative to gelatine (0: anechoic)
  double attenuation_db_per_cm_mhz = 0.2;
  double speed_of_sound_m_s = 1540.0;
  double density_kg_m3 = 1000.0;  // with the speed: acoustic impedance, hence reflections
};

enum class UsShape { kEllipsoid, kCylinder };

struct UsInclusion {
  std::string name;
  std::string kind;  // olive, grape, blueberry, screw
  int material = 0;  // index into UsPhantom::materials
  UsShape shape = UsShape::kEllipsoid;
  Offset pose;                            // centre and orientation in the phantom frame
  Vector3 semi_axes_m = Vector3::Zero();  // ellipsoid, along its local axes
  double radius_m = 0.0, length_m = 0.0;  // cylinder, axis along its local z
};

enum class UsBody { kBrainDome, kSlab };

struct UsPhantom {
  std::filesystem::path file;  // absolute
  std::string name;
  Offset base_T_phantom;  // where the phantom stands in the robot base frame
  UsBody body = UsBody::kBrainDome;
  // Brain dome (geometry::BrainDomeParams, same meaning), or a slab whose top is z = height_m.
  double length_m = 0.16, width_m = 0.13, height_m = 0.06, cap_cut = 0.3;
  double sulcus_depth_m = 0.003, gyrus_wavelength_m = 0.022, fold_warp = 2.0, rim_taper = 0.15;
  std::uint64_t dome_seed = 1;
  int body_material = 0;     // index into materials
  int support_material = 0;  // below z = 0 (the table)
  std::vector<UsMaterial> materials;
  std::vector<UsInclusion> inclusions;
};

struct UsConfidence {   // Karamalis et al. 2012 random-walk confidence, and the scan-line measure
  double alpha = 2.0;   // Beer-Lambert attenuation over the normalised depth
  double beta = 90.0;   // edge weight exp(-beta |dI|)
  double gamma = 0.05;  // extra penalty on horizontal edges
  int downsample = 2;   // the map is solved on rows / downsample (then upsampled)
  double tolerance = 1.0e-4;  // relative residual of the sparse solve
  int max_iterations = 400;
  double central_fraction = 0.5;  // the central region: this fraction of the lines
};

struct UsContact {                      // image-guided contact (src/ultrasound/contact)
  double confidence_threshold = 0.976;  // image measure to hold at (contact/contact_measure.hpp)
  double step_m = 2.5e-4;               // d_d decrement per image
  double frame_period_s = 0.05;         // one image (and one decision) per period
  double max_depth_m = 0.006;           // deepest d_d: -max_depth_m (into the undeformed surface)
  double force_max_n = 2.0;             // gives up at this force (below the contact limit)
};

struct UsGrabber {  // a real machine's video output through a V4L2 capture device
  std::string device;
  int width = 1920, height = 1080;
  std::string pixel_format = "YUYV";
  int fps = 30;
  int crop_x = 0, crop_y = 0, crop_width = 0, crop_height = 0;  // the B-mode region (px)
  double spacing_x_m = 0.0, spacing_y_m = 0.0;                  // of the cropped pixels
};

struct Ultrasound {
  std::string source = "sim";  // "sim" (bmode simulator on the phantom) or "v4l2" (grabber)
  UsProbe probe;
  UsDisplay display;
  UsConfidence confidence;
  UsContact contact;
  std::optional<UsSimulation> simulation;  // source sim
  // The phantom file (absolute; empty: none), read and validated by loadUsPhantom: on demand,
  // so board copies without it (tests' variants) still load.
  std::filesystem::path phantom_file;
  std::optional<UsGrabber> grabber;  // source v4l2
};

struct Board {
  std::string name;
  std::filesystem::path directory;
  bool simulated = true;
  Robot robot;
  Control control;
  Gains gains;
  Limits limits;
  Scan scan;
  std::vector<Bus> buses;
  std::vector<Drive> drives;
  std::optional<ForceTorqueSensor> ft;
  std::optional<Camera> camera;
  std::optional<Markers> markers;
  std::optional<PlantConfig> plant;  // simulated boards only
  std::optional<Ultrasound> ultrasound;

  const ToolFrame* frame(const std::string& frame_name) const;
  const Bus* bus(const std::string& bus_name) const;
};

// Loads and validates a phantom file (ultrasound.phantom; board_ultrasound.cpp). Throws
// BoardError naming the file, the field path, the value and what was expected.
UsPhantom loadUsPhantom(const std::filesystem::path& file);

// Loads and validates <dir>/board.yaml (or a yaml file given directly). Throws BoardError naming
// the file, the field path, the value found and what was expected; nothing partial is returned.
Board loadBoard(const std::filesystem::path& dir_or_file);

}  // namespace ius::board
