#include "sim/plant/plant.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include <mujoco/mujoco.h>
#include <Eigen/Eigenvalues>

namespace ius::sim {

namespace {

constexpr int kDof = board::kArmDof;
constexpr const char* kVfsName = "board_robot.urdf";

Eigen::Isometry3d isometry(const board::Offset& offset) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = board::rotationFromRpy(offset.rpy);
  pose.translation() = offset.xyz;
  return pose;
}

// MuJoCo fuses massless fixed-joint links into their parents by default, which would lose the
// flange body; keeping them lets the payloads and the probe wrench attach to the flange itself.
std::string urdfWithCompilerOptions(const std::filesystem::path& urdf) {
  std::ifstream in(urdf);
  if (!in) throw PlantError("plant: cannot read URDF " + urdf.string());
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::size_t robot = text.find("<robot");
  const std::size_t robot_end = robot == std::string::npos ? robot : text.find('>', robot);
  if (robot_end == std::string::npos) {
    throw PlantError("plant: URDF " + urdf.string() + " has no <robot> element");
  }
  if (text.find("<mujoco>") != std::string::npos) {
    throw PlantError("plant: URDF " + urdf.string() +
                     " already has a <mujoco> element; the plant sets the compiler options");
  }
  text.insert(robot_end + 1,
              "<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\" "
              "angle=\"radian\"/></mujoco>");
  return text;
}

mjModel* loadUrdf(const std::filesystem::path& urdf) {
  const std::string text = urdfWithCompilerOptions(urdf);
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB of file-name slots: not for the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kVfsName, static_cast<int>(text.size())) != 0) {
    throw PlantError("plant: cannot stage the URDF in MuJoCo's virtual file system");
  }
  const int file = mj_findFileVFS(vfs.get(), kVfsName);
  std::memcpy(vfs->filedata[file], text.data(), text.size());
  char error[1024] = {0};
  mjModel* model = mj_loadXML(kVfsName, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (model == nullptr) {
    throw PlantError("plant: MuJoCo cannot load " + urdf.string() + ": " + error);
  }
  return model;
}

// Adds rigid payloads (mass, CoM and inertia about the CoM, in the body frame) to a body's own
// mass properties, then writes them back in MuJoCo's principal-axes form.
void addPayloads(mjModel* m, int body, const std::vector<board::Payload>& payloads) {
  const Eigen::Map<const Eigen::Vector3d> body_com(m->body_ipos + 3 * body);
  const Eigen::Quaterniond body_iquat(m->body_iquat[4 * body], m->body_iquat[4 * body + 1],
                                      m->body_iquat[4 * body + 2], m->body_iquat[4 * body + 3]);
  const Eigen::Map<const Eigen::Vector3d> body_principal(m->body_inertia + 3 * body);

  struct Part {
    double mass;
    Eigen::Vector3d com;
    Eigen::Matrix3d inertia;  // about its CoM, body axes
  };
  std::vector<Part> parts;
  const Eigen::Matrix3d r = body_iquat.normalized().toRotationMatrix();
  parts.push_back({m->body_mass[body], body_com, r * body_principal.asDiagonal() * r.transpose()});
  for (const auto& payload : payloads) {
    Eigen::Matrix3d inertia;
    const auto& i = payload.inertia;  // ixx iyy izz ixy ixz iyz
    inertia << i[0], i[3], i[4], i[3], i[1], i[5], i[4], i[5], i[2];
    parts.push_back({payload.mass_kg, payload.com_m, inertia});
  }

  double mass = 0.0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  for (const auto& part : parts) {
    mass += part.mass;
    com += part.mass * part.com;
  }
  if (mass <= 0.0) return;
  com /= mass;
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
  for (const auto& part : parts) {  // parallel-axis theorem to the common CoM
    const Eigen::Vector3d d = part.com - com;
    inertia += part.inertia +
               part.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(inertia);
  Eigen::Matrix3d axes = eigen.eigenvectors();
  if (axes.determinant() < 0.0) axes.col(2) = -axes.col(2);
  const Eigen::Quaterniond quat(axes);

  m->body_mass[body] = mass;
  for (int k = 0; k < 3; ++k) {
    m->body_ipos[3 * body + k] = com[k];
    m->body_inertia[3 * body + k] = eigen.eigenvalues()[k];
  }
  m->body_iquat[4 * body] = quat.w();
  m->body_iquat[4 * body + 1] = quat.x();
  m->body_iquat[4 * body + 2] = quat.y();
  m->body_iquat[4 * body + 3] = quat.z();
}

Eigen::Isometry3d bodyPose(const mjData* d, int body) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * body);
  pose.translation() = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * body);
  return pose;
}

}  // namespace

Plant::Plant(const board::Board& board, const PlantOptions& options)
    : config_(board.plant.value_or(board::PlantConfig{})),
      options_(options),
      contact_model_(config_.tissue),
      tool_gravity_(board, options.gravity.value_or(board.robot.gravity)) {
  if (!(config_.timestep_s > 0.0)) {
    throw PlantError("plant.timestep_s = " + std::to_string(config_.timestep_s) + ": expected > 0");
  }
  model_ = loadUrdf(board.robot.urdf);
  try {
    if (model_->nv != kDof || model_->njnt != kDof) {
      throw PlantError("plant: " + board.robot.urdf.string() + " has " +
                       std::to_string(model_->njnt) + " moving joints: expected " +
                       std::to_string(kDof));
    }
    for (int j = 0; j < kDof; ++j) {
      if (model_->jnt_type[j] != mjJNT_HINGE) {
        throw PlantError(std::string("plant: joint ") + mj_id2name(model_, mjOBJ_JOINT, j) +
                         " is not revolute");
      }
    }
    flange_body_ = mj_name2id(model_, mjOBJ_BODY, board.robot.flange_link.c_str());
    if (flange_body_ < 0) {
      throw PlantError("plant: robot.flange_link = " + board.robot.flange_link +
                       ": not a link of " + board.robot.urdf.string());
    }
    addPayloads(model_, flange_body_, board.robot.payloads);
    model_->opt.timestep = config_.timestep_s;
    model_->opt.integrator = mjINT_EULER;
    model_->opt.disableflags |= mjDSBL_CONTACT;  // the only contact is the tissue model
    const Eigen::Vector3d gravity = options.gravity.value_or(board.robot.gravity);
    for (int k = 0; k < 3; ++k) model_->opt.gravity[k] = gravity[k];
    data_ = mj_makeData(model_);
    scratch_ = mj_makeData(model_);
    mj_setConst(model_, data_);  // derived constants follow the edited mass properties
  } catch (...) {
    if (data_ != nullptr) mj_deleteData(data_);
    if (scratch_ != nullptr) mj_deleteData(scratch_);
    mj_deleteModel(model_);
    throw;
  }

  if (const board::ToolFrame* tcp = board.frame("probe_tcp"))
    tcp_on_flange_ = isometry(tcp->on_flange);
  if (board.ft) {
    sensor_on_flange_ = isometry(board.ft->on_flange);
  } else if (const board::ToolFrame* sensor = board.frame("ft_sensor")) {
    sensor_on_flange_ = isometry(sensor->on_flange);
  }
  torque_max_ = board.limits.joints.torque_max;
  reset(JointVector::Zero());
}

Plant::~Plant() {
  mj_deleteData(scratch_);
  mj_deleteData(data_);
  mj_deleteModel(model_);
}

double Plant::timestep() const {
  return model_->opt.timestep;
}

void Plant::reset(const JointVector& q, const JointVector& qdot) {
  if (!q.allFinite() || !qdot.allFinite()) {
    throw std::invalid_argument("plant.reset: q and qdot must be finite");
  }
  mj_resetData(model_, data_);
  for (int i = 0; i < kDof; ++i) {
    data_->qpos[i] = q[i];
    data_->qvel[i] = qdot[i];
  }
  noise_.reseed(options_.seed.value_or(config_.seed));
  brakes_ = false;
  state_ = PlantState{};
  refreshKinematicsAndContact();
  publishState();
}

void Plant::setTissue(TissueSurface* tissue) {
  tissue_ = tissue;
  refreshKinematicsAndContact();
  publishState();
}

void Plant::setBrakes(bool engaged) {
  brakes_ = engaged;
  if (engaged) {
    for (int i = 0; i < kDof; ++i) data_->qvel[i] = 0.0;
  }
}

void Plant::setTorque(const JointVector& tau) {
  if (!tau.allFinite()) throw std::invalid_argument("plant.setTorque: non-finite torque");
  state_.tau_commanded = tau;
  for (int i = 0; i < kDof; ++i) {
    const double limit = torque_max_[i];
    state_.tau_applied[i] = limit > 0.0 ? std::clamp(tau[i], -limit, limit) : tau[i];
  }
}

void Plant::step(double dt) {
  const double substeps_real = dt / model_->opt.timestep;
  const long substeps = std::lround(substeps_real);
  if (!(dt > 0.0) || substeps < 1 || std::abs(substeps_real - substeps) > 1e-6) {
    throw std::invalid_argument("plant.step: dt = " + std::to_string(dt) +
                                ": expected a positive multiple of the timestep " +
                                std::to_string(model_->opt.timestep));
  }
  for (long k = 0; k < substeps; ++k) {
    if (brakes_) {  // ideal holding brakes: no motion, time goes on
      for (int i = 0; i < kDof; ++i) data_->qvel[i] = 0.0;
      data_->time += model_->opt.timestep;
      state_.tau_friction.setZero();
      refreshKinematicsAndContact();
      continue;
    }
    const JointVector qdot = Eigen::Map<const JointVector>(data_->qvel);
    state_.tau_friction = options_.joint_friction ? model::gazFrictionTorque(config_.friction, qdot)
                                                  : JointVector::Zero();
    const JointVector net = state_.tau_applied - state_.tau_friction;
    for (int i = 0; i < kDof; ++i) data_->qfrc_applied[i] = net[i];
    applyContactWrench();
    mj_step(model_, data_);
    refreshKinematicsAndContact();
  }
  publishState();
}

JointVector Plant::lastAcceleration() const {
  return Eigen::Map<const JointVector>(data_->qacc);
}

void Plant::refreshKinematicsAndContact() {
  mj_kinematics(model_, data_);
  mj_comPos(model_, data_);
  state_.flange = bodyPose(data_, flange_body_);
  state_.probe_tcp = state_.flange * tcp_on_flange_;
  state_.contact = ContactWrench{};
  if (tissue_ == nullptr) return;

  const Eigen::Vector3d tcp = state_.probe_tcp.translation();
  Eigen::Matrix<double, 3, kDof, Eigen::RowMajor> jacp;
  Eigen::Matrix<double, 3, kDof, Eigen::RowMajor> jacr;
  mj_jac(model_, data_, jacp.data(), jacr.data(), tcp.data(), flange_body_);
  const Eigen::Map<const JointVector> qvel(data_->qvel);
  state_.contact =
      contact_model_.compute(*tissue_, state_.probe_tcp.linear(), tcp, jacp * qvel, jacr * qvel);
}

void Plant::applyContactWrench() {
  // xfrc_applied acts at the body's centre of mass: move the moment there from the TCP.
  const Eigen::Map<const Eigen::Vector3d> com(data_->xipos + 3 * flange_body_);
  const Eigen::Vector3d& force = state_.contact.force;
  const Eigen::Vector3d torque =
      state_.contact.moment + (state_.probe_tcp.translation() - com).cross(force);
  for (int k = 0; k < 3; ++k) {
    data_->xfrc_applied[6 * flange_body_ + k] = force[k];
    data_->xfrc_applied[6 * flange_body_ + 3 + k] = torque[k];
  }
}

void Plant::publishState() {
  state_.time_s = data_->time;
  state_.q_true = Eigen::Map<const JointVector>(data_->qpos);
  state_.qdot_true = Eigen::Map<const JointVector>(data_->qvel);

  const Eigen::Isometry3d sensor = state_.flange * sensor_on_flange_;
  const Eigen::Matrix3d world_to_sensor = sensor.linear().transpose();
  const Eigen::Vector3d& force = state_.contact.force;
  const Eigen::Vector3d moment =
      state_.contact.moment + (state_.probe_tcp.translation() - sensor.translation()).cross(force);
  state_.wrench_true.head<3>() = world_to_sensor * force;
  state_.wrench_true.tail<3>() = world_to_sensor * moment;
  // The sensor also carries the probe: its weight is part of what it reads.
  state_.wrench_true += tool_gravity_.inSensorFrame(sensor.linear());

  const board::SensorNoise& sigma = config_.noise;
  const bool noisy = options_.sensor_noise;
  for (int i = 0; i < kDof; ++i) {
    state_.q[i] = state_.q_true[i] + (noisy ? noise_.sample(sigma.joint_position_rad) : 0.0);
    state_.qdot[i] =
        state_.qdot_true[i] + (noisy ? noise_.sample(sigma.joint_velocity_rad_s) : 0.0);
  }
  for (int k = 0; k < 6; ++k) {
    const double s = k < 3 ? sigma.force_n : sigma.torque_nm;
    state_.wrench[k] = state_.wrench_true[k] + (noisy ? noise_.sample(s) : 0.0);
  }
}

JointMatrix Plant::massMatrix(const JointVector& q) const {
  mj_resetData(model_, scratch_);
  for (int i = 0; i < kDof; ++i) scratch_->qpos[i] = q[i];
  mj_forward(model_, scratch_);
  Eigen::Matrix<double, kDof, kDof, Eigen::RowMajor> dense;
  mj_fullM(model_, dense.data(), scratch_->qM);
  return dense;
}

JointVector Plant::biasForces(const JointVector& q, const JointVector& qdot) const {
  mj_resetData(model_, scratch_);
  for (int i = 0; i < kDof; ++i) {
    scratch_->qpos[i] = q[i];
    scratch_->qvel[i] = qdot[i];
  }
  mj_forward(model_, scratch_);
  return Eigen::Map<const JointVector>(scratch_->qfrc_bias);
}

Eigen::Isometry3d Plant::flangePose(const JointVector& q) const {
  mj_resetData(model_, scratch_);
  for (int i = 0; i < kDof; ++i) scratch_->qpos[i] = q[i];
  mj_kinematics(model_, scratch_);
  return bodyPose(scratch_, flange_body_);
}

}  // namespace ius::sim
