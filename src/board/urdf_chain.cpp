#include "board/urdf_chain.hpp"

#include <map>
#include <set>

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

namespace ius::board {

namespace {

// Keeps urdfdom's error messages instead of letting them go to stderr only.
class CapturedLog : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    if (!text_.empty()) text_ += "; ";
    text_ += text;
  }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
};

}  // namespace

std::shared_ptr<urdf::ModelInterface> parseUrdfFile(const std::string& path, std::string& error) {
  CapturedLog log;
  console_bridge::useOutputHandler(&log);
  std::shared_ptr<urdf::ModelInterface> model = urdf::parseURDFFile(path);
  console_bridge::restorePreviousOutputHandler();
  if (!model) error = log.text().empty() ? "not a valid URDF" : "not a valid URDF: " + log.text();
  return model;
}

UrdfChain findUrdfChain(const urdf::ModelInterface& model, const std::string& base_link,
                        const std::string& tip_link) {
  UrdfChain chain;
  // urdfdom keeps one parent per link, so a second parent joint is only visible in the joints.
  std::map<std::string, std::string> parent_joint_of;
  for (const auto& [name, joint] : model.joints_) {
    const auto [it, inserted] = parent_joint_of.emplace(joint->child_link_name, name);
    if (!inserted) {
      chain.error = "link '" + joint->child_link_name + "' has two parent joints, '" + it->second +
                    "' and '" + name + "' (a URDF is a tree)";
      return chain;
    }
  }
  if (!model.getLink(base_link)) {
    chain.error = "no link named '" + base_link + "' (base_link)";
    return chain;
  }
  if (!model.getLink(tip_link)) {
    chain.error = "no link named '" + tip_link + "' (flange)";
    return chain;
  }
  std::set<std::string> visited{tip_link};
  for (std::string link = tip_link; link != base_link;) {
    const auto parent = parent_joint_of.find(link);
    if (parent == parent_joint_of.end()) {
      chain.error = "'" + tip_link + "' is not below '" + base_link + "' (the walk up from '" +
                    tip_link + "' ends at the root '" + link + "')";
      chain.joints.clear();
      return chain;
    }
    const urdf::JointConstSharedPtr joint = model.getJoint(parent->second);
    chain.joints.push_back(joint);
    link = joint->parent_link_name;
    if (!visited.insert(link).second) {
      chain.error = "cycle: joint '" + joint->name + "' leads back to link '" + link +
                    "', which is already below it";
      chain.joints.clear();
      return chain;
    }
  }
  chain.joints = {chain.joints.rbegin(), chain.joints.rend()};
  return chain;
}

bool isActuatedJoint(const urdf::Joint& joint) {
  return joint.type == urdf::Joint::REVOLUTE || joint.type == urdf::Joint::CONTINUOUS ||
         joint.type == urdf::Joint::PRISMATIC;
}

}  // namespace ius::board
