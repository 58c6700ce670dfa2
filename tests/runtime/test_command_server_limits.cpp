// Issue 10 item 14: a stop gets through whatever other clients do. Each of the three findings
// reproduced (a client that never reads its replies, a flood of hold filling the queue, 8 idle
// clients), plus the idle timeout. The reply bounds (2 s) are generous correctness bounds for
// "not blocked", not measurements.
#include <sys/socket.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "control/runtime/command_server.hpp"
#include "test_command_server_fixture.hpp"

using ius::runtime::CommandServer;
using ius::runtime::sendCommand;
using ius::runtime::ServerOptions;
using ius::runtime::testing::eventually;
using ius::runtime::testing::FakeRtLoop;
using ius::runtime::testing::RawClient;
using ius::runtime::testing::TempDir;

namespace {

const std::string kLongStatus(200, 's');

CommandServer makeServer(const std::filesystem::path& path, FakeRtLoop& rt, ServerOptions options) {
  return CommandServer(
      path, ius::runtime::CommandLimits{}, rt.commands, rt.results, rt.stop,
      [] { return kLongStatus; }, std::move(options));
}

// Writes 20000 `status` requests (about 4 MB of replies) without ever reading a reply; never
// blocks, so a broken server cannot hang the test.
void writeWithoutReading(RawClient& client, std::atomic<bool>& done) {
  const std::string burst = [] {
    std::string text;
    for (int i = 0; i < 100; ++i) text += "status\n";
    return text;
  }();
  for (int bursts = 0; bursts < 200 && !done.load();) {
    if (client.send(burst, 0.05)) {
      ++bursts;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));  // no room, or closed
    }
  }
}

}  // namespace

TEST_CASE("command server: a client that never reads does not delay another client's stop",
          "[runtime][server][item14]") {
  const TempDir dir;
  const auto path = dir / "control.sock";
  FakeRtLoop rt;
  rt.start();
  // A large output limit first: the reader is never dropped, so the stop must pass a client
  // whose socket is full (the blocking send of the old server hung here).
  const bool drop_slow = GENERATE(false, true);
  ServerOptions options;
  options.output_limit_bytes = drop_slow ? 64 * 1024 : 64 * 1024 * 1024;
  CommandServer server = makeServer(path, rt, options);
  server.start();

  RawClient slow(path);
  std::atomic<bool> done{false};
  std::thread writer([&] { writeWithoutReading(slow, done); });
  // Wait until the slow client's replies have filled its socket (several hundred KiB answered).
  REQUIRE(eventually(
      [&] { return server.accepted() > 5000 || server.counters().dropped_slow_clients > 0; },
      10.0));

  for (int i = 1; i <= 3; ++i) {
    CHECK(sendCommand(path, "stop", 2.0) == "ok stop " + std::to_string(i));
  }
  if (drop_slow) {
    CHECK(eventually([&] { return server.counters().dropped_slow_clients == 1; }, 10.0));
    CHECK(slow.closedByServer(10.0));
  } else {
    CHECK(server.counters().dropped_slow_clients == 0);
  }
  done = true;
  writer.join();
}

TEST_CASE("command server: a flood of hold filling the queue does not refuse a stop",
          "[runtime][server][item14]") {
  const TempDir dir;
  const auto path = dir / "control.sock";
  FakeRtLoop rt(4);
  rt.consume_commands = false;  // the command side is stuck: the queue fills and stays full
  rt.start();
  ServerOptions options;
  options.ack_timeout_s = 0.01;
  CommandServer server = makeServer(path, rt, options);
  server.start();

  std::atomic<int> queue_full{0};
  std::atomic<int> flood_replies{0};
  std::vector<std::thread> flooders;
  for (int f = 0; f < 3; ++f) {
    flooders.emplace_back([&] {
      RawClient flood(path);
      std::string lines;
      for (int i = 0; i < 300; ++i) lines += "hold\n";
      if (!flood.send(lines)) return;
      for (int i = 0; i < 300; ++i) {
        const auto reply = flood.readLine(10.0);
        if (!reply) return;
        ++flood_replies;
        if (reply->rfind("error command queue full (4 pending)", 0) == 0) ++queue_full;
      }
    });
  }
  REQUIRE(eventually([&] { return queue_full.load() > 0; }, 10.0));

  int stops_ok = 0;
  for (int i = 0; i < 50; ++i) {
    const std::string reply = sendCommand(path, "stop", 2.0);
    if (reply.rfind("ok stop ", 0) == 0) ++stops_ok;
  }
  CHECK(stops_ok == 50);
  for (auto& t : flooders) t.join();
  CHECK(flood_replies.load() == 900);
  CHECK(queue_full.load() > 800);  // queue full stays an error for every other command
  CHECK(rt.stops_popped_from_queue.load() == 0);
}

TEST_CASE("command server: idle clients at the client limit do not lock out a stop",
          "[runtime][server][item14]") {
  const TempDir dir;
  const auto path = dir / "control.sock";
  FakeRtLoop rt;
  rt.start();
  ServerOptions options;
  options.max_clients = 8;
  CommandServer server = makeServer(path, rt, options);
  server.start();

  std::vector<std::unique_ptr<RawClient>> idle;
  for (int i = 0; i < 8; ++i) idle.push_back(std::make_unique<RawClient>(path));
  REQUIRE(eventually([&] { return server.counters().clients_accepted == 8; }));

  CHECK(sendCommand(path, "stop", 2.0) == "ok stop 1");
  CHECK(server.counters().evicted == 1);
  // The first idle client (idle longest) was told why and closed; the others still work.
  CHECK(idle[0]->closedByServer(5.0));
  CHECK_THAT(idle[0]->readLine(0.0).value_or(""),
             Catch::StartsWith("error closed: 8 clients connected and this one was idle longest"));
  REQUIRE(idle[7]->send("status\n"));
  CHECK(idle[7]->readLine(5.0) == std::optional<std::string>("status " + kLongStatus));
}

TEST_CASE("command server: the idle timeout closes a silent client", "[runtime][server][item14]") {
  const TempDir dir;
  const auto path = dir / "control.sock";
  FakeRtLoop rt;
  rt.start();
  ServerOptions options;
  options.idle_timeout_s = 0.2;
  CommandServer server = makeServer(path, rt, options);
  server.start();

  RawClient silent(path);
  RawClient talking(path);
  // The talking client keeps sending for longer than the timeout and stays connected.
  for (int i = 0; i < 8; ++i) {
    REQUIRE(talking.send("status\n"));
    REQUIRE(talking.readLine(5.0).has_value());
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  CHECK(silent.closedByServer(5.0));
  CHECK(silent.readLine(0.0) == std::optional<std::string>("error closed: idle for 0.2 s"));
  CHECK(server.counters().idle_closed == 1);
  REQUIRE(talking.send("status\n"));
  CHECK(talking.readLine(5.0).has_value());
}
