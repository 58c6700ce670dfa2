#pragma once
// The simulated robot: MuJoCo loads the board's URDF and integrates its rigid-body dynamics,
// independent of our own model (control/model). On top of the bare URDF the plant adds the
// flange payloads, Gaz joint friction, the soft-tissue contact of the probe face and seeded
// sensor noise. It runs in lockstep: setTorque(tau), step(dt), state().
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "board/board.hpp"
#include "control/model/joint_friction.hpp"
#include "drivers/ft/tool_gravity.hpp"
#include "sim/plant/sensor_noise.hpp"
#include "sim/plant/tissue_surface.hpp"
#include "sim/plant/winkler_contact.hpp"

struct mjModel_;
struct mjData_;

namespace ius::sim {

using JointVector = board::JointArray;
using JointMatrix = Eigen::Matrix<double, board::kArmDof, board::kArmDof>;
using Vector6 = board::Vector6;

struct PlantError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Test-time overrides of what the board says.
struct PlantOptions {
  std::optional<std::uint64_t> seed;       // default: board.plant.seed
  bool sensor_noise = true;                // false: measured == true readings
  bool joint_friction = true;              // false: no Gaz friction
  std::optional<Eigen::Vector3d> gravity;  // default: board.robot.gravity
};

struct PlantState {
  double time_s = 0.0;
  // What the sensors report (with noise).
  JointVector q = JointVector::Zero();
  JointVector qdot = JointVector::Zero();
  // F/T reading in the sensor frame (board ft_sensor frame on the flange): force (N), then moment
  // (Nm) about the sensor origin: the wrench the tissue exerts on the probe plus the weight of
  // what the sensor carries (payloads on_ft_sensor). No bias; the slow probe's inertial load is
  // neglected. The reader tares and compensates (ft::ToolGravityCompensation).
  Vector6 wrench = Vector6::Zero();
  // Truth.
  JointVector q_true = JointVector::Zero();
  JointVector qdot_true = JointVector::Zero();
  Vector6 wrench_true = Vector6::Zero();                        // the reading without noise
  Eigen::Isometry3d flange = Eigen::Isometry3d::Identity();     // in the world (= base) frame
  Eigen::Isometry3d probe_tcp = Eigen::Isometry3d::Identity();  // in the world frame
  ContactWrench contact;                                        // world frame, about the TCP
  JointVector tau_commanded = JointVector::Zero();
  JointVector tau_applied = JointVector::Zero();   // after the drives' torque saturation
  JointVector tau_friction = JointVector::Zero();  // consumed by friction in the last substep
};

class Plant {
 public:
  // Loads board.robot.urdf into MuJoCo and adds board.robot.payloads and board.plant. Throws
  // PlantError naming what is wrong (URDF, flange link, joint count, timestep).
  explicit Plant(const board::Board& board, const PlantOptions& options = {});
  ~Plant();
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // Sets the configuration, zero torque and time 0, and re-seeds the noise: the same reset and
  // torque sequence reproduce the same run bit for bit.
  void reset(const JointVector& q, const JointVector& qdot = JointVector::Zero());
  // The tissue the probe face touches (not owned; nullptr: free space).
  void setTissue(TissueSurface* tissue);
  // Joint torques for the next step(s); saturated at limits.joints.torque_max. Non-finite
  // torques are rejected (std::invalid_argument) and the last good torque is kept.
  void setTorque(const JointVector& tau);
  // Holding brakes (applied when the drives' torque is off after a category-0/1 stop): while
  // engaged the joints stand still whatever the torque; the tissue wrench is still reported.
  void setBrakes(bool engaged);
  bool brakesEngaged() const { return brakes_; }
  // Advances by dt, a whole number of MuJoCo timesteps (std::invalid_argument otherwise).
  void step(double dt);
  const PlantState& state() const { return state_; }

  double timestep() const;
  const WinklerContact& contactModel() const { return contact_model_; }
  // The joint acceleration of the last MuJoCo substep.
  JointVector lastAcceleration() const;

  // MuJoCo's own dynamics at (q, qdot), evaluated on scratch data (the run is not disturbed).
  JointMatrix massMatrix(const JointVector& q) const;
  JointVector biasForces(const JointVector& q, const JointVector& qdot) const;  // C qdot + g
  Eigen::Isometry3d flangePose(const JointVector& q) const;

 private:
  void refreshKinematicsAndContact();
  void applyContactWrench();
  void publishState();

  mjModel_* model_ = nullptr;
  mjData_* data_ = nullptr;
  mjData_* scratch_ = nullptr;
  int flange_body_ = -1;
  board::PlantConfig config_;
  PlantOptions options_;
  Eigen::Isometry3d tcp_on_flange_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d sensor_on_flange_ = Eigen::Isometry3d::Identity();
  JointVector torque_max_ = JointVector::Zero();  // 0: no saturation
  WinklerContact contact_model_;
  ft::ToolGravity tool_gravity_;  // the probe's weight, in every F/T reading
  TissueSurface* tissue_ = nullptr;
  bool brakes_ = false;
  SensorNoise noise_;
  PlantState state_;
};

}  // namespace ius::sim
