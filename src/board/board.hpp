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

struct Limits {
  JointLimits joints;
  ForceLimits force;
  double probe_speed_max_m_s = 0.05;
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
};

struct Markers {
  std::string dictionary;  // an OpenCV aruco dictionary name, e.g. DICT_4X4_50
  double size_m = 0.0;
  std::vector<int> ids;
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
  // Setpoint generator limits per channel: (s1, s2) in m/s..., d in m/s..., psi in rad/s...
  MotionLimit tangent{0.01, 0.05, 0.5};
  MotionLimit normal{0.005, 0.02, 0.2};
  MotionLimit rotation{0.5, 1.0, 10.0};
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

  const ToolFrame* frame(const std::string& frame_name) const;
  const Bus* bus(const std::string& bus_name) const;
};

// Loads and validates <dir>/board.yaml (or a yaml file given directly). Throws BoardError naming
// the file, the field path, the value found and what was expected; nothing partial is returned.
Board loadBoard(const std::filesystem::path& dir_or_file);

}  // namespace ius::board
