#pragma once
// The URDF as a tree and the serial chain through it, for the board loader (drive order and
// limits against the URDF's) and the model builder. Start-up only: allocates and may be slow.
//
// Contract: parseUrdfFile never loops; findUrdfChain visits each link at most once, so a cyclic or
// malformed URDF ends in an error naming the joint or link, never in a loop or unbounded memory.
// urdfdom itself rejects missing links and a URDF without a root; it does not notice two parent
// joints for one link (the later one silently wins) or a cycle beside a rooted tree, which is
// where a tip-to-base walk used to loop.
#include <string>
#include <vector>

#include <memory>

#include <urdf_model/model.h>

namespace ius::board {

// The parsed URDF, or nullptr with urdfdom's reason in `error` (urdfdom logs it through
// console_bridge; it is captured here so the caller can put it into one line).
std::shared_ptr<urdf::ModelInterface> parseUrdfFile(const std::string& path, std::string& error);

struct UrdfChain {
  std::vector<urdf::JointConstSharedPtr> joints;  // base to tip, fixed joints included
  std::string error;                              // empty when the chain is sound
  bool ok() const { return error.empty(); }
};

// The joints from base_link down to tip_link. Fails when a link has two parent joints, when the
// walk from the tip comes back to a link it already passed (a cycle), or when it reaches the
// root without passing base_link.
UrdfChain findUrdfChain(const urdf::ModelInterface& model, const std::string& base_link,
                        const std::string& tip_link);

// True for the joints a drive moves (revolute, continuous, prismatic): not fixed, floating or
// planar.
bool isActuatedJoint(const urdf::Joint& joint);

}  // namespace ius::board
