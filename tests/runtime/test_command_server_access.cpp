// Issue 10 item 15: who may command. The socket's mode whatever the umask, its group, the
// SO_PEERCRED check (a child process that became `nobody` connects), and start-up that never
// unlinks anything but a stale socket of ours and refuses while another instance is live.
#include <fcntl.h>
#include <grp.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <cstring>
#include <fstream>
#include <string>

#include "control/runtime/command_server.hpp"
#include "control/runtime/socket_access.hpp"
#include "test_command_server_fixture.hpp"

using ius::runtime::CommandServer;
using ius::runtime::sendCommand;
using ius::runtime::ServerOptions;
using ius::runtime::testing::FakeRtLoop;
using ius::runtime::testing::TempDir;

namespace {

constexpr uid_t kNobody = 65534;
constexpr gid_t kNogroup = 65534;
constexpr gid_t kTestGroup = 12345;  // a gid nobody on the machine has

CommandServer makeServer(const std::filesystem::path& path, FakeRtLoop& rt,
                         ServerOptions options = {}) {
  return CommandServer(
      path, ius::runtime::CommandLimits{}, rt.commands, rt.results, rt.stop,
      [] { return std::string("mode=hold"); }, std::move(options));
}

struct ChildOutcome {
  int connect_errno = 0;  // 0: connected
  std::string reply;      // the first line the server sent
};

// Forks a child that drops to uid `nobody` (primary gid `nogroup`, supplementary `groups`),
// connects to `path`, sends "status" and reports the connect errno and the reply line.
ChildOutcome connectAsNobody(const std::filesystem::path& path, std::vector<gid_t> groups) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
  int report[2];
  REQUIRE(::pipe(report) == 0);
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {  // async-signal-safe calls only from here on
    ::close(report[0]);
    int error = 0;
    char reply[256] = {};
    std::size_t length = 0;
    if (::setgroups(groups.size(), groups.data()) != 0 || ::setgid(kNogroup) != 0 ||
        ::setuid(kNobody) != 0) {
      error = -1;
    } else {
      const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
      if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0) {
        error = errno;
      } else {
        // The server may already have closed a denied peer: no SIGPIPE.
        [[maybe_unused]] const ssize_t sent = ::send(fd, "status\n", 7, MSG_NOSIGNAL);
        char c = 0;
        while (length + 1 < sizeof reply && ::read(fd, &c, 1) == 1 && c != '\n') {
          reply[length++] = c;
        }
      }
    }
    [[maybe_unused]] ssize_t n = ::write(report[1], &error, sizeof error);
    n = ::write(report[1], reply, length);
    ::_exit(0);
  }
  ::close(report[1]);
  ChildOutcome outcome;
  REQUIRE(::read(report[0], &outcome.connect_errno, sizeof outcome.connect_errno) ==
          sizeof outcome.connect_errno);
  char buffer[256];
  ssize_t n;
  while ((n = ::read(report[0], buffer, sizeof buffer)) > 0) {
    outcome.reply.append(buffer, static_cast<std::size_t>(n));
  }
  ::close(report[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  REQUIRE(outcome.connect_errno != -1);  // the child could not drop its privileges
  return outcome;
}

mode_t modeOf(const std::filesystem::path& path) {
  struct stat info {};
  REQUIRE(::lstat(path.c_str(), &info) == 0);
  return info.st_mode;
}

gid_t groupOf(const std::filesystem::path& path) {
  struct stat info {};
  REQUIRE(::lstat(path.c_str(), &info) == 0);
  return info.st_gid;
}

void makeStaleSocket(const std::filesystem::path& path, bool keep_listening, int& fd) {
  fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof(address.sun_path) - 1);
  REQUIRE(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) == 0);
  if (keep_listening) {
    REQUIRE(::listen(fd, 4) == 0);
  } else {
    ::close(fd);  // the file stays: a crashed run's socket
    fd = -1;
  }
}

}  // namespace

TEST_CASE("command server: the socket is mode 0660 with its group even under umask 000",
          "[runtime][server][item15]") {
  const TempDir dir;
  const auto path = dir / "control.sock";
  FakeRtLoop rt;
  rt.start();
  const mode_t saved = ::umask(0);
  CommandServer server = makeServer(path, rt);
  server.start();
  ::umask(saved);
  CHECK(S_ISSOCK(modeOf(path)));
  CHECK((modeOf(path) & 07777) == 0660);
  CHECK(groupOf(path) == ::getegid());
  CHECK(sendCommand(path, "status") == "status mode=hold");

  if (::geteuid() == 0) {  // a group given by gid: chown needs root for a group we are not in
    const auto other = dir / "other.sock";
    FakeRtLoop other_rt;
    other_rt.start();
    ServerOptions options;
    options.group = std::to_string(kTestGroup);
    CommandServer grouped = makeServer(other, other_rt, options);
    grouped.start();
    CHECK(groupOf(other) == kTestGroup);
  }
}

TEST_CASE("command server: the socket's directory is created 0750 or refused when unsafe",
          "[runtime][server][item15]") {
  const TempDir dir;
  FakeRtLoop rt;
  rt.start();
  const auto created = dir / "run-ius";
  const mode_t saved = ::umask(0);
  {
    CommandServer server = makeServer(created / "control.sock", rt);
    server.start();
    CHECK((modeOf(created) & 07777) == 0750);
  }
  ::umask(saved);

  const auto open_dir = dir / "world-writable";
  std::filesystem::create_directory(open_dir);
  REQUIRE(::chmod(open_dir.c_str(), 0777) == 0);
  CommandServer refused = makeServer(open_dir / "control.sock", rt);
  CHECK_THROWS_WITH(refused.start(), Catch::Contains(open_dir.string()) &&
                                         Catch::Contains("world-writable") &&
                                         Catch::Contains("without the sticky bit"));
}

TEST_CASE("command server: SO_PEERCRED refuses a peer outside the group",
          "[runtime][server][item15]") {
  if (::geteuid() != 0) {
    WARN("not root: cannot fork a child as another user, peer-credential test skipped");
    return;
  }
  const TempDir dir;
  REQUIRE(::chmod(dir.path().c_str(), 0755) == 0);  // nobody may reach the socket's directory
  const auto path = dir / "control.sock";
  FakeRtLoop rt;
  rt.start();

  SECTION("mode 0660: the file mode stops nobody at connect()") {
    CommandServer server = makeServer(path, rt);
    server.start();
    CHECK(connectAsNobody(path, {}).connect_errno == EACCES);
  }
  SECTION("mode 0666: the peer check answers and closes") {
    ServerOptions options;
    options.socket_mode = 0666;
    CommandServer server = makeServer(path, rt, options);
    server.start();
    const ChildOutcome outcome = connectAsNobody(path, {});
    CHECK(outcome.connect_errno == 0);
    CHECK(outcome.reply == "error access denied: peer uid 65534 is not in group " +
                               ius::runtime::describeGroup(::getegid()));
    CHECK(server.counters().denied == 1);
    CHECK(server.counters().clients_accepted == 0);
    CHECK(sendCommand(path, "status") == "status mode=hold");  // root still may
  }
  SECTION("a member of the group through a supplementary group is allowed") {
    ServerOptions options;
    options.group = std::to_string(kTestGroup);
    CommandServer server = makeServer(path, rt, options);
    server.start();
    const ChildOutcome outcome = connectAsNobody(path, {kTestGroup});
    CHECK(outcome.connect_errno == 0);
    CHECK(outcome.reply == "status mode=hold");
    CHECK(server.counters().denied == 0);
  }
  SECTION("a member through the primary gid is allowed") {
    ServerOptions options;
    options.group = std::to_string(kNogroup);
    CommandServer server = makeServer(path, rt, options);
    server.start();
    CHECK(connectAsNobody(path, {}).reply == "status mode=hold");
  }
}

TEST_CASE("command server: a regular file or a directory at the path is never deleted",
          "[runtime][server][item15]") {
  const TempDir dir;
  const auto path = dir / "control.sock";
  FakeRtLoop rt;
  rt.start();
  SECTION("a regular file") {
    std::ofstream(path) << "precious\n";
    CommandServer server = makeServer(path, rt);
    CHECK_THROWS_WITH(server.start(), Catch::Contains(path.string()) &&
                                          Catch::Contains("is a regular file, not a socket"));
    std::ifstream kept(path);
    std::string text;
    std::getline(kept, text);
    CHECK(text == "precious");
  }
  SECTION("a directory") {
    std::filesystem::create_directory(path);
    CommandServer server = makeServer(path, rt);
    CHECK_THROWS_WITH(server.start(), Catch::Contains(path.string()) &&
                                          Catch::Contains("is a directory, not a socket"));
    CHECK(std::filesystem::is_directory(path));
  }
}

TEST_CASE("command server: a second instance refuses to start and the first keeps serving",
          "[runtime][server][item15]") {
  const TempDir dir;
  const auto path = dir / "control.sock";
  FakeRtLoop rt, second_rt;
  rt.start();
  second_rt.start();
  CommandServer first = makeServer(path, rt);
  first.start();
  CommandServer second = makeServer(path, second_rt);
  CHECK_THROWS_WITH(second.start(), Catch::Contains("another ius-control holds " + path.string()));
  CHECK(sendCommand(path, "stop") == "ok stop 1");
  second.stop();  // must not unlink the first one's socket
  CHECK(sendCommand(path, "status") == "status mode=hold");
}

TEST_CASE("command server: a socket someone still listens on is not taken over",
          "[runtime][server][item15]") {
  const TempDir dir;
  const auto path = dir / "control.sock";
  int listener = -1;
  makeStaleSocket(path, true, listener);  // a live process without our lock file
  FakeRtLoop rt;
  rt.start();
  CommandServer server = makeServer(path, rt);
  CHECK_THROWS_WITH(server.start(), Catch::Contains("another ius-control holds " + path.string()));
  CHECK(S_ISSOCK(modeOf(path)));
  ::close(listener);
}

TEST_CASE("command server: a stale socket of a crashed run is replaced",
          "[runtime][server][item15]") {
  const TempDir dir;
  const auto path = dir / "control.sock";
  int unused = -1;
  makeStaleSocket(path, false, unused);
  REQUIRE(S_ISSOCK(modeOf(path)));
  FakeRtLoop rt;
  rt.start();
  CommandServer server = makeServer(path, rt);
  server.start();
  CHECK(sendCommand(path, "stop") == "ok stop 1");
  CHECK(std::filesystem::exists(dir / "control.sock.lock"));
}
