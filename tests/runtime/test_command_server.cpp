#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "control/runtime/command_server.hpp"

using ius::runtime::Command;
using ius::runtime::CommandType;
using ius::runtime::sendCommand;

namespace {

std::filesystem::path socketPath(const char* what) {
  return std::filesystem::temp_directory_path() /
         ("ius-" + std::string(what) + "-" + std::to_string(getpid()) + ".sock");
}

}  // namespace

TEST_CASE("command server: a protocol exchange over the Unix socket", "[runtime][server]") {
  ius::runtime::SpscRing<Command> queue(4);
  const auto path = socketPath("cmd");
  ius::runtime::CommandServer server(path, ius::runtime::CommandLimits{}, queue,
                                     [] { return std::string("mode=hold cycle=42"); });
  server.start();
  CHECK(sendCommand(path, "gravity") == "ok gravity 1");
  CHECK(sendCommand(path, "contact -0.002") == "ok contact 2");
  CHECK(sendCommand(path, "contact 5") == "error contact: d_d = 5 is outside [-0.012, 0.05] m");
  CHECK(sendCommand(path, "status") == "status mode=hold cycle=42");
  CHECK_THAT(sendCommand(path, std::string(600, 'x')),
             Catch::StartsWith("error line longer than 512"));

  // The RT side receives exactly the accepted commands, in order, with their sequence numbers.
  Command command;
  REQUIRE(queue.tryPop(command));
  CHECK(command.type == CommandType::kGravity);
  CHECK(command.sequence == 1);
  REQUIRE(queue.tryPop(command));
  CHECK(command.type == CommandType::kContact);
  CHECK(command.distance_m == -0.002);
  CHECK(command.sequence == 2);
  CHECK_FALSE(queue.tryPop(command));

  // A full queue is refused with a reason, not dropped silently.
  for (int i = 0; i < 4; ++i) CHECK_THAT(sendCommand(path, "hold"), Catch::StartsWith("ok hold"));
  CHECK_THAT(sendCommand(path, "hold"), Catch::StartsWith("error command queue full (4 pending)"));
  CHECK(server.accepted() == 7);
  CHECK(server.rejected() == 3);
  server.stop();
  CHECK_FALSE(std::filesystem::exists(path));
  CHECK_THROWS_WITH(sendCommand(path, "hold"), Catch::Contains("cannot connect"));
}
