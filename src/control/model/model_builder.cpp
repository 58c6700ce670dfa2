#include "control/model/model_builder.hpp"

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "board/urdf_chain.hpp"

namespace ius::model {

namespace {

Transform fromUrdfPose(const urdf::Pose& pose) {
  Transform transform;
  transform.translation = Vector3(pose.position.x, pose.position.y, pose.position.z);
  double x = 0, y = 0, z = 0, w = 1;
  pose.rotation.getQuaternion(x, y, z, w);
  transform.rotation = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  return transform;
}

Matrix3 symmetricInertia(double ixx, double iyy, double izz, double ixy, double ixz, double iyz) {
  Matrix3 inertia;
  inertia << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  return inertia;
}

// Adds a rigid body (mass, CoM and inertia about the CoM, all in the body frame) to `body`.
void addRigidBody(Inertia& body, double mass, const Vector3& com, const Matrix3& about_com) {
  if (mass <= 0.0) return;
  const double total = body.mass + mass;
  const Vector3 combined_com = (body.mass * body.com + mass * com) / total;
  auto shifted = [](double m, const Vector3& offset) -> Matrix3 {
    return m * (offset.squaredNorm() * Matrix3::Identity() - offset * offset.transpose());
  };
  body.rotational_about_com = body.rotational_about_com +
                              shifted(body.mass, body.com - combined_com) + about_com +
                              shifted(mass, com - combined_com);
  body.mass = total;
  body.com = combined_com;
}

void addLinkInertia(Inertia& body, const urdf::Link& link, const Transform& placement) {
  if (!link.inertial) return;
  const auto& inertial = *link.inertial;
  const Transform origin = placement * fromUrdfPose(inertial.origin);
  const Matrix3 local = symmetricInertia(inertial.ixx, inertial.iyy, inertial.izz, inertial.ixy,
                                         inertial.ixz, inertial.iyz);
  addRigidBody(body, inertial.mass, origin.translation,
               origin.rotation * local * origin.rotation.transpose());
}

void setName(std::array<char, 32>& out, const std::string& name) {
  if (name.size() >= out.size()) throw ModelError("name too long for the model: '" + name + "'");
  out.fill('\0');
  std::memcpy(out.data(), name.data(), name.size());
}

void addFrame(Model& model, const std::string& name, int joint, const Transform& placement) {
  if (model.frame_count >= kMaxFrames) {
    throw ModelError("more than " + std::to_string(kMaxFrames) + " frames");
  }
  if (frameIndex(model, name) >= 0) throw ModelError("frame '" + name + "' defined twice");
  Frame& frame = model.frames[static_cast<std::size_t>(model.frame_count++)];
  setName(frame.name, name);
  frame.joint = joint;
  frame.placement = placement;
}

}  // namespace

Model buildModel(const ChainSpec& spec) {
  std::string parse_error;
  const auto urdf_model = board::parseUrdfFile(spec.urdf_path, parse_error);
  if (!urdf_model) throw ModelError(spec.urdf_path + ": " + parse_error);
  if (!urdf_model->getLink(spec.base_link)) {
    throw ModelError(spec.urdf_path + ": no link named '" + spec.base_link + "' (base_link)");
  }
  if (!urdf_model->getLink(spec.tip_link)) {
    throw ModelError(spec.urdf_path + ": no link named '" + spec.tip_link + "' (flange)");
  }
  // One walk for the loader and the builder: it visits each link once, so a cycle or a link
  // with two parents is an error naming them, not an endless walk.
  const board::UrdfChain found = board::findUrdfChain(*urdf_model, spec.base_link, spec.tip_link);
  if (!found.ok()) throw ModelError(spec.urdf_path + ": " + found.error);
  const std::vector<urdf::JointConstSharedPtr>& chain = found.joints;

  Model model;
  model.gravity = spec.gravity;
  Inertia ignored_base;  // bodies fixed to the base do not move: their inertia plays no part
  int body = -1;         // the moving body that the current link is rigidly attached to
  Transform pending;     // current link frame in that body's frame
  addFrame(model, spec.base_link, -1, Transform{});
  for (const auto& joint : chain) {
    const urdf::Link& child = *urdf_model->getLink(joint->child_link_name);
    const Transform origin = fromUrdfPose(joint->parent_to_joint_origin_transform);
    switch (joint->type) {
      case urdf::Joint::FIXED:
        pending = pending * origin;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        if (body + 1 >= kDof) {
          throw ModelError(spec.urdf_path + ": more than " + std::to_string(kDof) +
                           " moving joints between '" + spec.base_link + "' and '" + spec.tip_link +
                           "'");
        }
        ++body;
        Joint& out = model.joints[static_cast<std::size_t>(body)];
        out.origin = pending * origin;
        classifyOrigin(out);
        const Vector3 axis(joint->axis.x, joint->axis.y, joint->axis.z);
        if (axis.norm() < 1e-12) throw ModelError(joint->name + ": zero joint axis");
        out.axis = axis.normalized();
        setName(model.joint_names[static_cast<std::size_t>(body)], joint->name);
        const bool limited = joint->type == urdf::Joint::REVOLUTE && joint->limits;
        model.limits.position_min[body] = limited ? joint->limits->lower : -M_PI;
        model.limits.position_max[body] = limited ? joint->limits->upper : M_PI;
        model.limits.velocity_max[body] = joint->limits ? joint->limits->velocity : 0.0;
        model.limits.effort_max[body] = joint->limits ? joint->limits->effort : 0.0;
        pending = Transform{};
        break;
      }
      default:
        throw ModelError(spec.urdf_path + ": joint '" + joint->name +
                         "' is neither revolute, continuous nor fixed");
    }
    Inertia& carrier =
        body < 0 ? ignored_base : model.joints[static_cast<std::size_t>(body)].inertia;
    addLinkInertia(carrier, child, pending);
    addFrame(model, child.name, body, pending);
  }
  if (body + 1 != kDof) {
    throw ModelError(spec.urdf_path + ": " + std::to_string(body + 1) + " moving joints between '" +
                     spec.base_link + "' and '" + spec.tip_link + "', expected " +
                     std::to_string(kDof));
  }

  // The flange, its tool frames and the payloads, all rigidly on the last body.
  addFrame(model, "flange", body, pending);
  for (const auto& tool : spec.tool_frames) {
    Transform offset;
    offset.translation = tool.on_flange.xyz;
    offset.rotation = rotationFromRpy(tool.on_flange.rpy);
    addFrame(model, tool.name, body, pending * offset);
  }
  Inertia& last = model.joints[static_cast<std::size_t>(body)].inertia;
  for (const auto& payload : spec.payloads) {
    const auto& i = payload.inertia;
    addRigidBody(last, payload.mass_kg, pending * payload.com_m,
                 pending.rotation * symmetricInertia(i[0], i[1], i[2], i[3], i[4], i[5]) *
                     pending.rotation.transpose());
  }
  return model;
}

ChainSpec chainSpecFromBoard(const board::Board& board) {
  ChainSpec spec;
  spec.urdf_path = board.robot.urdf.string();
  spec.base_link = board.robot.base_link;
  spec.tip_link = board.robot.flange_link;
  spec.gravity = board.robot.gravity;
  spec.tool_frames = board.robot.frames;
  spec.payloads = board.robot.payloads;
  return spec;
}

Model buildModel(const board::Board& board) {
  Model model = buildModel(chainSpecFromBoard(board));
  // The board may tighten the URDF's limits; the model carries the board's.
  model.limits.position_min = board.limits.joints.position_min;
  model.limits.position_max = board.limits.joints.position_max;
  model.limits.velocity_max = board.limits.joints.velocity_max;
  model.limits.effort_max = board.limits.joints.torque_max;
  return model;
}

}  // namespace ius::model
