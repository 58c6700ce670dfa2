// The command server's replies: "ok" only once the RT loop has applied the command (issue 10
// item 3, server half), the refusal's text otherwise, "not acknowledged" when the RT loop does
// not answer, one command outstanding per client with its later lines answered in order, and
// stop requested through the StopChannel the moment it is read (item 14).
#include <unistd.h>

#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "control/runtime/command_server.hpp"
#include "test_command_server_fixture.hpp"

using ius::runtime::Command;
using ius::runtime::CommandResult;
using ius::runtime::CommandServer;
using ius::runtime::CommandType;
using ius::runtime::describeCommandResult;
using ius::runtime::Refusal;
using ius::runtime::sendCommand;
using ius::runtime::ServerOptions;
using ius::runtime::testing::eventually;
using ius::runtime::testing::FakeRtLoop;
using ius::runtime::testing::RawClient;
using ius::runtime::testing::TempDir;
using ius::runtime::testing::withAckTimeout;

namespace {

CommandServer makeServer(const std::filesystem::path& path, FakeRtLoop& rt,
                         ServerOptions options = {}) {
  return CommandServer(
      path, ius::runtime::CommandLimits{}, rt.commands, rt.results, rt.stop,
      [] { return std::string("mode=hold cycle=42"); }, std::move(options));
}

}  // namespace

TEST_CASE("command server: the transitional constructor answers ok when queued",
          "[runtime][server]") {
  const TempDir dir;
  ius::runtime::SpscRing<Command> queue(4);
  const auto path = dir / "control.sock";
  CommandServer server(path, ius::runtime::CommandLimits{}, queue,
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

TEST_CASE("command server: ok comes only after the RT loop's result", "[runtime][server]") {
  const TempDir dir;
  FakeRtLoop rt;
  rt.withhold_type = static_cast<int>(CommandType::kHold);
  rt.start();
  CommandServer server = makeServer(dir / "control.sock", rt, withAckTimeout(10.0));
  server.start();

  RawClient client(dir / "control.sock");
  REQUIRE(client.send("hold\n"));
  // The command reached the RT loop, which has not answered: no reply (not "ok when queued").
  REQUIRE(eventually([&] { return rt.commands.sizeApprox() == 0; }));
  CHECK_FALSE(client.readLine(0.2).has_value());
  CHECK(rt.results_pushed.load() == 0);

  rt.release_withheld = true;
  const auto reply = client.readLine(5.0);
  REQUIRE(reply.has_value());
  CHECK(*reply == "ok hold 1");
  CHECK(rt.results_pushed.load() == 1);  // counted before the push, so before the reply
  CHECK(server.counters().accepted == 1);
}

TEST_CASE("command server: a refusal comes back as its reason", "[runtime][server]") {
  const TempDir dir;
  FakeRtLoop rt;
  rt.judge = [](const Command& command) {
    CommandResult result;
    if (command.type == CommandType::kContact) result.refusal = Refusal::kRestarted;
    if (command.type == CommandType::kMoveJoints) {
      result.refusal = Refusal::kJointVelocity;
      result.index = 3;
      result.value = 9.5;
      result.limit = 2.175;
    }
    return result;
  };
  rt.start();
  CommandServer server = makeServer(dir / "control.sock", rt);
  server.start();
  const auto path = dir / "control.sock";

  CommandResult restarted;
  restarted.sequence = 1;
  restarted.type = CommandType::kContact;
  restarted.refusal = Refusal::kRestarted;
  CHECK(sendCommand(path, "contact -0.004") == describeCommandResult(restarted));
  CHECK_THAT(sendCommand(path, "contact -0.004"),
             Catch::StartsWith("error contact: state = restarted"));
  CHECK_THAT(sendCommand(path, "move_joints 0 0 0 0 0 0 0 0.001"),
             Catch::StartsWith("error move_joints: q4 peak velocity = 9.5 rad/s is above the "
                               "limit 2.175 rad/s"));
  CHECK(sendCommand(path, "reset") == "ok reset 4");
  CHECK(server.counters().accepted == 1);
  CHECK(server.counters().rejected == 3);
}

TEST_CASE("command server: no RT answer within the ack timeout is not acknowledged",
          "[runtime][server]") {
  const TempDir dir;
  FakeRtLoop rt;
  rt.consume_commands = false;
  rt.apply_stops = false;
  rt.start();
  CommandServer server = makeServer(dir / "control.sock", rt, withAckTimeout(0.1));
  server.start();
  const auto path = dir / "control.sock";

  CommandResult unanswered;
  unanswered.refusal = Refusal::kNotAcknowledged;
  unanswered.value = 0.1;
  unanswered.type = CommandType::kHold;
  unanswered.sequence = 1;
  CHECK(sendCommand(path, "hold") == describeCommandResult(unanswered));
  CHECK_THAT(describeCommandResult(unanswered), Catch::Contains("0.1 s"));
  unanswered.type = CommandType::kStop;
  CHECK(sendCommand(path, "stop") == describeCommandResult(unanswered));
  CHECK(server.counters().not_acknowledged == 2);
  CHECK(server.counters().accepted == 0);
}

TEST_CASE("command server: one command outstanding per client, other clients not delayed",
          "[runtime][server]") {
  const TempDir dir;
  FakeRtLoop rt;
  rt.withhold_type = static_cast<int>(CommandType::kHold);
  rt.start();
  CommandServer server = makeServer(dir / "control.sock", rt, withAckTimeout(10.0));
  server.start();

  RawClient first(dir / "control.sock");
  REQUIRE(first.send("hold\nstatus\ngravity\n"));  // pipelined: hold is outstanding
  REQUIRE(eventually([&] { return rt.commands.sizeApprox() == 0 && server.accepted() == 0; }));

  // Another client's command goes through while the first one's hold waits.
  RawClient second(dir / "control.sock");
  REQUIRE(second.send("gravity\n"));
  const auto second_reply = second.readLine(5.0);
  REQUIRE(second_reply.has_value());
  CHECK(*second_reply == "ok gravity 2");
  CHECK_FALSE(first.readLine(0.05).has_value());  // still waiting, status included (in order)

  rt.release_withheld = true;
  CHECK(first.readLine(5.0) == std::optional<std::string>("ok hold 1"));
  CHECK(first.readLine(5.0) == std::optional<std::string>("status mode=hold cycle=42"));
  CHECK(first.readLine(5.0) == std::optional<std::string>("ok gravity 3"));
}

TEST_CASE("command server: stop is requested when read, even behind an outstanding command",
          "[runtime][server]") {
  const TempDir dir;
  FakeRtLoop rt;
  rt.withhold_type = static_cast<int>(CommandType::kHold);
  rt.start();
  CommandServer server = makeServer(dir / "control.sock", rt, withAckTimeout(10.0));
  server.start();

  RawClient client(dir / "control.sock");
  REQUIRE(client.send("hold\nstop\n"));
  // The RT loop applies the stop while the hold's reply is still outstanding.
  REQUIRE(eventually([&] { return rt.stop.applied.load() >= 1; }));
  CHECK_FALSE(client.readLine(0.05).has_value());

  rt.release_withheld = true;
  CHECK(client.readLine(5.0) == std::optional<std::string>("ok hold 1"));
  CHECK(client.readLine(5.0) == std::optional<std::string>("ok stop 1"));
  CHECK(rt.stops_popped_from_queue.load() == 0);  // never through the command queue
  CHECK(rt.stop.requested.load() == 1);
}
