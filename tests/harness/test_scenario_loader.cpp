// The scenario loader is strict like the board loader: unknown keys, unknown faults and bad
// values are refused in one line naming the file, the field and the value.
#include <catch2/catch.hpp>

#include <unistd.h>
#include <filesystem>
#include <fstream>
#include <string>

#include "harness/scenario_loader.hpp"

using Catch::Contains;
using ius::harness::loadScenario;
using ius::harness::ScenarioError;

namespace {

std::string writeScenario(const std::string& name, const std::string& text) {
  const std::string dir = "/tmp/ius-harness-test-" + std::to_string(getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

const char* kGood = R"(description: "a scenario"
mode: lockstep
duration_s: 2
board: {set: {limits.force.contact_limit_n: 2.5}}
timeline:
  - {at: 1.0, fault: drive_silent, joint: 4, for: 0.1}
  - {at: 0.3, command: reset, reply: "ok reset"}
expect:
  events: [joint_lost, {kind: contact_force, limit: 2.5}]
  final_safety: stop1
)";

}  // namespace

TEST_CASE("scenario loader: a good file loads with its steps sorted by time", "[harness]") {
  const auto s = loadScenario(writeScenario("good", kGood));
  CHECK(s.name == "good");
  CHECK(s.mode == ius::harness::Mode::kLockstep);
  REQUIRE(s.timeline.size() == 2);
  CHECK(s.timeline[0].command == "reset");
  CHECK(s.timeline[1].fault == "drive_silent");
  CHECK(s.timeline[1].joint == 3);  // 0-based
  CHECK(s.timeline[1].duration_s == Approx(0.1));
  REQUIRE(s.board_edits.size() == 1);
  CHECK(s.board_edits[0].path == "limits.force.contact_limit_n");
  REQUIRE(s.expect.events.has_value());
  CHECK(s.expect.events->size() == 2);
  CHECK(*s.expect.events->at(1).limit == Approx(2.5));
}

TEST_CASE("scenario loader: refusals name the field and the value", "[harness]") {
  std::string text = kGood;
  SECTION("an unknown key") {
    text.replace(text.find("duration_s"), 10, "duraton_s: 2\nduration_s");
    CHECK_THROWS_WITH(loadScenario(writeScenario("bad1", text)), Contains("duraton_s"));
  }
  SECTION("an unknown fault") {
    text.replace(text.find("drive_silent"), 12, "drive_silnt");
    CHECK_THROWS_WITH(loadScenario(writeScenario("bad2", text)),
                      Contains("timeline[0].fault") && Contains("'drive_silnt'"));
  }
  SECTION("a joint fault without its joint") {
    text.replace(text.find("joint: 4, "), 10, "");
    CHECK_THROWS_AS(loadScenario(writeScenario("bad3", text)), ScenarioError);
  }
  SECTION("a bad time") {
    text.replace(text.find("at: 1.0"), 7, "at: -1");
    CHECK_THROWS_WITH(loadScenario(writeScenario("bad4", text)), Contains("at") && Contains("-1"));
  }
  SECTION("an unknown safety event") {
    text.replace(text.find("joint_lost"), 10, "joint_lots");
    CHECK_THROWS_WITH(loadScenario(writeScenario("bad5", text)), Contains("joint_lots"));
  }
  SECTION("a step past the duration") {
    text.replace(text.find("at: 1.0"), 7, "at: 9.0");
    CHECK_THROWS_WITH(loadScenario(writeScenario("bad6", text)), Contains("within duration_s"));
  }
  SECTION("a duplicate key") {
    text.replace(text.find("mode: lockstep"), 14, "mode: lockstep\nmode: processes");
    CHECK_THROWS_WITH(loadScenario(writeScenario("bad7", text)), Contains("duplicate key"));
  }
}

TEST_CASE("scenario loader: every shipped scenario loads", "[harness]") {
  const auto all = ius::harness::loadScenarios(std::string(IUS_SOURCE_DIR) + "/tests/scenarios");
  CHECK(all.size() >= 40);
  int processes = 0;
  for (const auto& s : all) processes += s.mode == ius::harness::Mode::kProcesses;
  CHECK(processes >= 8);
}
