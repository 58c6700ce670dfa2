// Issue 10 item 17: a cyclic or malformed URDF must end in a ModelError naming the joint or link,
// never in a loop. The old tip-to-base walk followed parent joints until it met the base: on a
// cycle it never did, and grew its joint list without bound (1 GB in 13 s in ius-control).
// Each build runs in a forked child with an alarm, so a regression fails this test instead of
// eating the machine's memory.
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "board/board.hpp"
#include "control/model/model_builder.hpp"

namespace {

using namespace ius;
using Catch::Matchers::Contains;

struct Outcome {
  bool finished = false;  // the child returned within the alarm
  bool threw = false;     // buildModel threw ModelError
  std::string message;
};

Outcome buildInChild(const model::ChainSpec& spec) {
  int pipe_fds[2];
  REQUIRE(pipe(pipe_fds) == 0);
  const pid_t child = fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    close(pipe_fds[0]);
    alarm(10);  // the fixed builder takes milliseconds
    std::string report;
    try {
      model::buildModel(spec);
      report = "built";
    } catch (const model::ModelError& error) {
      report = std::string("threw:") + error.what();
    } catch (const std::exception& error) {
      report = std::string("other:") + error.what();
    }
    const ssize_t written = write(pipe_fds[1], report.data(), report.size());
    _exit(written == static_cast<ssize_t>(report.size()) ? 0 : 3);
  }
  close(pipe_fds[1]);
  std::string report;
  char buffer[512];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof buffer)) > 0;) report.append(buffer, n);
  close(pipe_fds[0]);
  int status = 0;
  waitpid(child, &status, 0);
  Outcome outcome;
  outcome.finished = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (report.rfind("threw:", 0) == 0) {
    outcome.threw = true;
    outcome.message = report.substr(6);
  } else {
    outcome.message = report;
  }
  return outcome;
}

// The crafted URDFs, removed when the test process ends.
std::vector<std::string>& craftedFiles() {
  static struct Files {
    std::vector<std::string> paths;
    ~Files() {
      for (const auto& path : paths) std::remove(path.c_str());
    }
  } files;
  return files.paths;
}

std::string writeUrdf(const std::string& tag, const std::string& body) {
  const std::string path =
      "/tmp/ius_test_malformed_" + tag + "_" + std::to_string(getpid()) + ".urdf";
  craftedFiles().push_back(path);
  std::ofstream(path) << "<?xml version=\"1.0\"?>\n<robot name=\"" + tag + "\">\n" + body +
                             "</robot>\n";
  return path;
}

std::string link(const std::string& name) {
  return "  <link name=\"" + name + "\"/>\n";
}

std::string joint(const std::string& name, const std::string& parent, const std::string& child) {
  return "  <joint name=\"" + name + "\" type=\"revolute\"><parent link=\"" + parent +
         "\"/><child link=\"" + child +
         "\"/><axis xyz=\"0 0 1\"/><limit lower=\"-1\" upper=\"1\" effort=\"10\" "
         "velocity=\"1\"/></joint>\n";
}

model::ChainSpec specFor(const std::string& urdf, const std::string& base, const std::string& tip) {
  model::ChainSpec spec;
  spec.urdf_path = urdf;
  spec.base_link = base;
  spec.tip_link = tip;
  return spec;
}

// The sim Panda with `extra` inserted before </robot>.
std::string pandaWith(const std::string& tag, const std::string& extra) {
  const model::ChainSpec sim = model::chainSpecFromBoard(board::loadBoard(IUS_BOARDS_DIR "/sim"));
  std::ifstream in(sim.urdf_path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t end = text.rfind("</robot>");
  REQUIRE(end != std::string::npos);
  text.insert(end, extra);
  const std::string path =
      "/tmp/ius_test_malformed_" + tag + "_" + std::to_string(getpid()) + ".urdf";
  craftedFiles().push_back(path);
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST_CASE("model: a cycle beside a rooted tree is an error naming the joint, not a loop",
          "[model][bad-input][urdf]") {
  // urdfdom accepts it: 'world' is the one link without a parent; a and b are each other's.
  const std::string urdf =
      writeUrdf("cycle", link("world") + link("a") + link("b") + joint("j_ab", "a", "b") +
                             joint("j_ba", "b", "a"));
  const Outcome outcome = buildInChild(specFor(urdf, "world", "b"));
  INFO(outcome.message);
  REQUIRE(outcome.finished);
  CHECK(outcome.threw);
  CHECK_THAT(outcome.message,
             Contains(urdf) && Contains("cycle: joint 'j_ba'") && Contains("back to link 'b'"));
}

TEST_CASE("model: a link that is its own parent is a cycle", "[model][bad-input][urdf]") {
  const std::string urdf = writeUrdf("self", link("world") + link("a") + joint("j_self", "a", "a"));
  const Outcome outcome = buildInChild(specFor(urdf, "world", "a"));
  INFO(outcome.message);
  REQUIRE(outcome.finished);
  CHECK(outcome.threw);
  CHECK_THAT(outcome.message, Contains("cycle: joint 'j_self'") && Contains("link 'a'"));
}

TEST_CASE("model: a joint whose child is an ancestor gives that link two parents",
          "[model][bad-input][urdf]") {
  // urdfdom keeps one parent per link and drops the other silently.
  const std::string urdf = pandaWith("ancestor", joint("back_to_2", "panda_link5", "panda_link2"));
  const Outcome outcome = buildInChild(specFor(urdf, "panda_link0", "panda_link8"));
  INFO(outcome.message);
  REQUIRE(outcome.finished);
  CHECK(outcome.threw);
  CHECK_THAT(outcome.message, Contains("link 'panda_link2' has two parent joints") &&
                                  Contains("'panda_joint2'") && Contains("'back_to_2'"));
}

TEST_CASE("model: two parents for a link off the chain are refused too",
          "[model][bad-input][urdf]") {
  const std::string urdf =
      pandaWith("two_parents", link("tool") + joint("tool_a", "panda_link7", "tool") +
                                   joint("tool_b", "panda_link8", "tool"));
  const Outcome outcome = buildInChild(specFor(urdf, "panda_link0", "panda_link8"));
  INFO(outcome.message);
  REQUIRE(outcome.finished);
  CHECK(outcome.threw);
  CHECK_THAT(outcome.message,
             Contains("link 'tool'") && Contains("'tool_a'") && Contains("'tool_b'"));
}

TEST_CASE("model: a chain that never reaches the tip names both links",
          "[model][bad-input][urdf]") {
  // The tip hangs off the base, beside the arm: walking up from it never meets panda_link3.
  const std::string urdf = pandaWith(
      "side_branch", link("camera_mount") + joint("mount", "panda_link0", "camera_mount"));
  const Outcome outcome = buildInChild(specFor(urdf, "panda_link3", "camera_mount"));
  INFO(outcome.message);
  REQUIRE(outcome.finished);
  CHECK(outcome.threw);
  CHECK_THAT(outcome.message, Contains("'camera_mount' is not below 'panda_link3'") &&
                                  Contains("root 'panda_link0'"));
}

TEST_CASE("model: urdfdom's own refusals reach the message", "[model][bad-input][urdf]") {
  // A joint to a link that does not exist.
  const std::string missing =
      writeUrdf("missing_link", link("world") + link("a") + joint("j_ghost", "a", "ghost") +
                                    joint("j_a", "world", "a"));
  Outcome outcome = buildInChild(specFor(missing, "world", "a"));
  INFO(outcome.message);
  REQUIRE(outcome.finished);
  CHECK(outcome.threw);
  CHECK_THAT(outcome.message, Contains("ghost") && Contains("j_ghost"));

  // Every link has a parent: no root.
  const std::string rootless = writeUrdf(
      "rootless", link("a") + link("b") + joint("j_ab", "a", "b") + joint("j_ba", "b", "a"));
  outcome = buildInChild(specFor(rootless, "a", "b"));
  INFO(outcome.message);
  REQUIRE(outcome.finished);
  CHECK(outcome.threw);
  CHECK_THAT(outcome.message, Contains("root"));
}
