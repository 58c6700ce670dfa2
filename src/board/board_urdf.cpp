// The board against its URDF: the chain from base_link to flange_link is a sound tree (no cycle,
// one parent per link), the drives name its moving joints in order, base to flange, and no joint
// limit of the board exceeds the URDF's <limit>. The board may tighten the URDF, never widen it.
#include <algorithm>
#include <cmath>
#include <sstream>

#include "board/board_sections.hpp"
#include "board/urdf_chain.hpp"

namespace ius::board {

namespace {

std::string numberText(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// Above `limit` by more than rounding: the two numbers are usually the same decimal text.
bool exceeds(double value, double limit) {
  return value > limit + 1e-9 * std::max(1.0, std::abs(limit));
}

std::vector<urdf::JointConstSharedPtr> movingJoints(const Board& board, const YamlField& robot) {
  const YamlField urdf_field = robot.at("urdf");
  std::string error;
  const auto parsed = parseUrdfFile(board.robot.urdf.string(), error);
  if (!parsed) urdf_field.fail("a valid URDF (" + error + ")");
  const std::string file = board.robot.urdf.filename().string();
  if (!parsed->getLink(board.robot.base_link)) robot.at("base_link").fail("a link of " + file);
  if (!parsed->getLink(board.robot.flange_link)) robot.at("flange_link").fail("a link of " + file);
  const UrdfChain chain = findUrdfChain(*parsed, board.robot.base_link, board.robot.flange_link);
  if (!chain.ok()) {
    urdf_field.fail("a URDF tree with a chain from '" + board.robot.base_link + "' to '" +
                    board.robot.flange_link + "' (" + chain.error + ")");
  }
  std::vector<urdf::JointConstSharedPtr> moving;
  for (const auto& joint : chain.joints) {
    if (isActuatedJoint(*joint)) moving.push_back(joint);
  }
  if (moving.size() != static_cast<std::size_t>(kArmDof)) {
    robot.at("flange_link")
        .fail("a link " + std::to_string(kArmDof) + " moving joints below '" +
              board.robot.base_link + "' in " + file + " (found " + std::to_string(moving.size()) +
              ")");
  }
  return moving;
}

// Drives map to joints by position; the name is the check that the positions are right.
void checkDriveOrder(const Board& board, const YamlField& root,
                     const std::vector<urdf::JointConstSharedPtr>& moving) {
  const std::vector<YamlField> drive_fields = root.at("drives").sequence();
  std::string names;
  for (const auto& joint : moving) names += (names.empty() ? "" : ", ") + joint->name;
  for (std::size_t i = 0; i < moving.size(); ++i) {
    const std::string& named = board.drives[i].joint;
    if (named == moving[i]->name) continue;
    const auto at = std::find_if(moving.begin(), moving.end(),
                                 [&named](const auto& joint) { return joint->name == named; });
    const YamlField field = drive_fields[i].at("joint");
    if (at == moving.end()) {
      field.fail("the name of a moving joint of " + board.robot.urdf.filename().string() + " (" +
                 names + ")");
    }
    field.fail("'" + moving[i]->name + "': drives are listed in joint order, base to flange ('" +
               named + "' is joint " + std::to_string(at - moving.begin() + 1) + ")");
  }
}

void checkJointLimits(const Board& board, const YamlField& root,
                      const std::vector<urdf::JointConstSharedPtr>& moving) {
  const YamlField limits = root.at("limits").at("joints");
  const JointLimits& board_limits = board.limits.joints;
  const std::string file = board.robot.urdf.filename().string();
  for (std::size_t i = 0; i < moving.size(); ++i) {
    const urdf::Joint& joint = *moving[i];
    if (!joint.limits) continue;  // a continuous joint may leave them open
    const urdf::JointLimits& urdf_limits = *joint.limits;
    const auto element = [&](const char* key) { return limits.at(key).sequence()[i]; };
    const auto of = [&](const char* what) {
      return ", the " + std::string(what) + " of '" + joint.name + "' in " + file;
    };
    const int index = static_cast<int>(i);
    if (urdf_limits.effort > 0.0 && exceeds(board_limits.torque_max[index], urdf_limits.effort)) {
      element("torque_max").fail("at most " + numberText(urdf_limits.effort) + of("effort limit"));
    }
    if (urdf_limits.velocity > 0.0 &&
        exceeds(board_limits.velocity_max[index], urdf_limits.velocity)) {
      element("velocity_max")
          .fail("at most " + numberText(urdf_limits.velocity) + of("velocity limit"));
    }
    if (joint.type == urdf::Joint::CONTINUOUS) continue;
    if (exceeds(urdf_limits.lower, board_limits.position_min[index])) {
      element("position_min")
          .fail("at least " + numberText(urdf_limits.lower) + of("lower position limit"));
    }
    if (exceeds(board_limits.position_max[index], urdf_limits.upper)) {
      element("position_max")
          .fail("at most " + numberText(urdf_limits.upper) + of("upper position limit"));
    }
  }
}

}  // namespace

void checkAgainstUrdf(const Board& board, const YamlField& root) {
  const std::vector<urdf::JointConstSharedPtr> moving = movingJoints(board, root.at("robot"));
  checkDriveOrder(board, root, moving);
  checkJointLimits(board, root, moving);
}

}  // namespace ius::board
