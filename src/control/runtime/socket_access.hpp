#pragma once
// Who may command the robot through the command socket (docs/command-protocol.md, "Access"):
//  - the socket lives in a directory owned by this process's user or root that nobody else can
//    write (world-writable only with the sticky bit, as /tmp); a missing directory is created
//    with mode 0750 and the socket's group;
//  - the socket file gets an explicit mode (0660) and group after bind(), before listen(), so
//    the umask never decides and nobody can connect before the mode is set;
//  - every accepted peer is checked with SO_PEERCRED: allowed are this process's uid, root, and
//    members of the socket's group: the peer's primary gid or one of its supplementary groups as
//    the kernel recorded them at connect() (SO_PEERGROUPS; getgrouplist() on the peer's user
//    name when the kernel lacks it);
//  - on start only a stale socket of ours is ever unlinked: a path that is not a socket, a
//    socket someone is still accepting on, or a socket owned by another user is an error.
#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ius::runtime {

// "" -> this process's effective gid; a decimal gid; or a group name. Throws std::runtime_error
// naming the value when it is neither.
gid_t resolveSocketGroup(const std::string& group);

// "ius (gid 990)", or "gid 12345" for a gid without a name.
std::string describeGroup(gid_t gid);

// Developer runs and tests: root -> /run/ius/control.sock (what the systemd unit uses); a user
// with $XDG_RUNTIME_DIR -> $XDG_RUNTIME_DIR/ius/control.sock; else /tmp/ius-<uid>/control.sock.
std::filesystem::path defaultCommandSocketPath();

// Creates the socket's directory (one level, mode 0750, group `group`) when it does not exist;
// refuses (std::runtime_error naming the directory and the finding) one that is not a
// directory, is world-writable without the sticky bit, or is owned by neither this process's
// user nor root.
void prepareSocketDirectory(const std::filesystem::path& directory, gid_t group);

// Nothing at `path`: returns. A socket of this user that nobody accepts on (a crashed run's):
// unlinked. Anything else throws, naming the path and what it is: "is a regular file", "is a
// directory", "another ius-control holds <path>", "is owned by uid N". Call it while holding
// the InstanceLock.
void removeStaleSocket(const std::filesystem::path& path);

struct PeerCredentials {
  pid_t pid = 0;
  uid_t uid = 0;
  gid_t gid = 0;
  std::vector<gid_t> groups;  // supplementary groups at connect() time
};

// SO_PEERCRED (+ SO_PEERGROUPS) of a connected Unix socket; nullopt when the kernel gives none.
std::optional<PeerCredentials> readPeerCredentials(int fd);

class PeerPolicy {
 public:
  PeerPolicy(uid_t own_uid, gid_t group);

  // Empty when the peer may command; else the reply line, e.g.
  // "error access denied: peer uid 65534 is not in group ius (gid 990)".
  std::string denial(const PeerCredentials& peer) const;
  std::string denialWithoutCredentials() const;

 private:
  uid_t own_uid_;
  gid_t group_;
  std::string group_text_;
};

}  // namespace ius::runtime
