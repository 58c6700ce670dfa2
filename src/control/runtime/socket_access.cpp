#include "control/runtime/socket_access.hpp"

#include <grp.h>
#include <pwd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

namespace ius::runtime {
namespace {

std::string octalMode(mode_t mode) {
  char text[16];
  std::snprintf(text, sizeof text, "%04o", static_cast<unsigned>(mode & 07777));
  return text;
}

const char* fileKind(mode_t mode) {
  if (S_ISREG(mode)) return "a regular file";
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISLNK(mode)) return "a symbolic link";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  return "an unknown kind of file";
}

std::optional<std::string> groupName(gid_t gid) {
  std::vector<char> buffer(4096);
  group entry{};
  group* found = nullptr;
  while (::getgrgid_r(gid, &entry, buffer.data(), buffer.size(), &found) == ERANGE) {
    buffer.resize(buffer.size() * 2);
  }
  if (found == nullptr) return std::nullopt;
  return std::string(found->gr_name);
}

// The peer's groups from the user database, for kernels without SO_PEERGROUPS.
std::vector<gid_t> groupsOfUser(uid_t uid, gid_t primary) {
  std::vector<char> buffer(4096);
  passwd entry{};
  passwd* found = nullptr;
  while (::getpwuid_r(uid, &entry, buffer.data(), buffer.size(), &found) == ERANGE) {
    buffer.resize(buffer.size() * 2);
  }
  if (found == nullptr) return {};
  int count = 64;
  std::vector<gid_t> groups(static_cast<std::size_t>(count));
  while (::getgrouplist(found->pw_name, primary, groups.data(), &count) < 0) {
    groups.resize(static_cast<std::size_t>(count) + 1);
    count = static_cast<int>(groups.size());
  }
  groups.resize(static_cast<std::size_t>(count));
  return groups;
}

}  // namespace

gid_t resolveSocketGroup(const std::string& group) {
  if (group.empty()) return ::getegid();
  if (std::all_of(group.begin(), group.end(), [](char c) { return c >= '0' && c <= '9'; })) {
    errno = 0;
    char* end = nullptr;
    const unsigned long value = std::strtoul(group.c_str(), &end, 10);
    if (errno != 0 || *end != '\0' || value >= static_cast<unsigned long>(static_cast<gid_t>(-1))) {
      throw std::runtime_error("socket group = '" + group + "' is not a valid gid");
    }
    return static_cast<gid_t>(value);
  }
  std::vector<char> buffer(4096);
  struct group entry {};
  struct group* found = nullptr;
  int error = 0;
  while ((error = ::getgrnam_r(group.c_str(), &entry, buffer.data(), buffer.size(), &found)) ==
         ERANGE) {
    buffer.resize(buffer.size() * 2);
  }
  if (found == nullptr) {
    throw std::runtime_error("socket group = '" + group + "' is neither a group name nor a gid" +
                             (error != 0 ? std::string(": ") + std::strerror(error) : ""));
  }
  return found->gr_gid;
}

std::string describeGroup(gid_t gid) {
  const std::optional<std::string> name = groupName(gid);
  const std::string number = "gid " + std::to_string(gid);
  return name ? *name + " (" + number + ")" : number;
}

std::filesystem::path defaultCommandSocketPath() {
  if (::geteuid() == 0) return "/run/ius/control.sock";
  const char* runtime_dir = std::getenv("XDG_RUNTIME_DIR");
  if (runtime_dir != nullptr && runtime_dir[0] == '/') {
    return std::filesystem::path(runtime_dir) / "ius" / "control.sock";
  }
  return std::filesystem::path("/tmp") / ("ius-" + std::to_string(::geteuid())) / "control.sock";
}

void prepareSocketDirectory(const std::filesystem::path& directory, gid_t group) {
  const std::string dir = directory.empty() ? std::string(".") : directory.string();
  struct stat info {};
  if (::stat(dir.c_str(), &info) != 0) {
    if (errno != ENOENT) {
      throw std::runtime_error("command socket directory '" + dir +
                               "': cannot stat: " + std::strerror(errno));
    }
    // Ours: 0750 whatever the umask, with the socket's group so its members can reach it.
    if (::mkdir(dir.c_str(), 0700) != 0 && errno != EEXIST) {
      throw std::runtime_error("command socket directory '" + dir +
                               "': cannot create: " + std::strerror(errno));
    }
    if (::chown(dir.c_str(), static_cast<uid_t>(-1), group) != 0 ||
        ::chmod(dir.c_str(), 0750) != 0) {
      throw std::runtime_error("command socket directory '" + dir + "': cannot give it group " +
                               describeGroup(group) + " and mode 0750: " + std::strerror(errno));
    }
    if (::stat(dir.c_str(), &info) != 0) {
      throw std::runtime_error("command socket directory '" + dir +
                               "': cannot stat: " + std::strerror(errno));
    }
  }
  if (!S_ISDIR(info.st_mode)) {
    throw std::runtime_error("command socket directory '" + dir + "' is " + fileKind(info.st_mode) +
                             ", not a directory");
  }
  if ((info.st_mode & S_IWOTH) != 0 && (info.st_mode & S_ISVTX) == 0) {
    throw std::runtime_error("command socket directory '" + dir + "' is world-writable (mode " +
                             octalMode(info.st_mode) +
                             ") without the sticky bit: anyone could replace the socket");
  }
  if (info.st_uid != ::geteuid() && info.st_uid != 0) {
    throw std::runtime_error("command socket directory '" + dir + "' is owned by uid " +
                             std::to_string(info.st_uid) + ", not by this process's uid " +
                             std::to_string(::geteuid()) + " or root");
  }
}

void removeStaleSocket(const std::filesystem::path& path) {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) {
    if (errno == ENOENT) return;
    throw std::runtime_error("command socket '" + path.string() +
                             "': cannot stat: " + std::strerror(errno));
  }
  if (!S_ISSOCK(info.st_mode)) {
    throw std::runtime_error("command socket path '" + path.string() + "' is " +
                             fileKind(info.st_mode) + ", not a socket: refusing to replace it");
  }
  // A socket someone still accepts on is live, whoever holds it.
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string text = path.string();
  if (text.size() >= sizeof(address.sun_path)) {
    throw std::runtime_error("command socket path '" + text + "' is longer than " +
                             std::to_string(sizeof(address.sun_path) - 1) + " characters");
  }
  std::memcpy(address.sun_path, text.c_str(), text.size() + 1);
  const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (probe < 0) throw std::runtime_error(std::string("socket(AF_UNIX): ") + std::strerror(errno));
  const int connected =
      ::connect(probe, reinterpret_cast<const sockaddr*>(&address), sizeof(address));
  const int error = errno;
  ::close(probe);
  if (connected == 0 || error == EAGAIN) {  // EAGAIN: listening, backlog full
    throw std::runtime_error("another ius-control holds " + text +
                             " (a process accepts connections on it)");
  }
  if (info.st_uid != ::geteuid()) {
    throw std::runtime_error("command socket '" + text + "' is owned by uid " +
                             std::to_string(info.st_uid) + ", not by this process's uid " +
                             std::to_string(::geteuid()) + ": refusing to replace it");
  }
  if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
    throw std::runtime_error("command socket '" + text +
                             "': cannot remove the stale socket: " + std::strerror(errno));
  }
}

std::optional<PeerCredentials> readPeerCredentials(int fd) {
  ucred credentials{};
  socklen_t length = sizeof credentials;
  if (::getsockopt(fd, SOL_SOCKET, SO_PEERCRED, &credentials, &length) != 0 ||
      length != sizeof credentials) {
    return std::nullopt;
  }
  PeerCredentials peer;
  peer.pid = credentials.pid;
  peer.uid = credentials.uid;
  peer.gid = credentials.gid;
  peer.groups.resize(64);
  for (;;) {
    socklen_t bytes = static_cast<socklen_t>(peer.groups.size() * sizeof(gid_t));
    if (::getsockopt(fd, SOL_SOCKET, SO_PEERGROUPS, peer.groups.data(), &bytes) == 0) {
      peer.groups.resize(bytes / sizeof(gid_t));
      break;
    }
    if (errno == ERANGE && bytes / sizeof(gid_t) > peer.groups.size()) {
      peer.groups.resize(bytes / sizeof(gid_t));
      continue;
    }
    peer.groups = groupsOfUser(peer.uid, peer.gid);  // kernel < 4.13: the user database
    break;
  }
  return peer;
}

PeerPolicy::PeerPolicy(uid_t own_uid, gid_t group)
    : own_uid_(own_uid), group_(group), group_text_(describeGroup(group)) {}

std::string PeerPolicy::denial(const PeerCredentials& peer) const {
  if (peer.uid == own_uid_ || peer.uid == 0 || peer.gid == group_) return {};
  if (std::find(peer.groups.begin(), peer.groups.end(), group_) != peer.groups.end()) return {};
  return "error access denied: peer uid " + std::to_string(peer.uid) + " is not in group " +
         group_text_;
}

std::string PeerPolicy::denialWithoutCredentials() const {
  return "error access denied: the peer's credentials (SO_PEERCRED) are unavailable";
}

}  // namespace ius::runtime
