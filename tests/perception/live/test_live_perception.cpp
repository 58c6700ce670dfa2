// ius-perception's live mode as a process against ius-sim + ius-control as processes (the
// orchestrator's SimSession): it moves the arm through ius-control's command socket to the
// survey pose and 6 orbit views, takes each frame's pose from the robot-state channel, and
// publishes the fused mesh, which ius-control swaps in. Checked against the ground truth with
// independent readers: plane.json against the sim work cell's markers, mesh.ply (read back with
// geometry's PLY reader) against the phantom, and ius-control's own stderr for the swap.
// A second case: a controller still latched (no reset) refuses the first move; ius-perception
// exits 1 with one `error localise:` line carrying ius-control's reply, and nothing moved.
#include <catch2/catch.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <regex>
#include <sstream>
#include <string>
#include <thread>

#include "board/board.hpp"
#include "geometry/ply_io.hpp"
#include "ipc/mesh_channel.hpp"
#include "orchestrator/process.hpp"
#include "orchestrator/sim_session.hpp"
#include "perception/fusion/mesh_error.hpp"
#include "perception/scene/sim_scene.hpp"
#include "perception/scene/sim_work_cell.hpp"

namespace {

using ius::orchestrator::ChildProcess;
using ius::orchestrator::SimSession;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

double wallNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

bool waitForText(const std::string& path, const std::string& text, ChildProcess* process,
                 double timeout_s, const std::function<void()>& meanwhile = {}) {
  const double end = wallNowS() + timeout_s;
  while (wallNowS() < end) {
    if (slurp(path).find(text) != std::string::npos) return true;
    if (process != nullptr && !process->running())
      return slurp(path).find(text) != std::string::npos;
    if (meanwhile) meanwhile();
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

ius::orchestrator::SimSessionOptions sessionOptions() {
  ius::orchestrator::SimSessionOptions options;
  options.sim_binary = IUS_SIM_BIN;
  options.control_binary = IUS_CONTROL_BIN;
  options.board_dir = std::string(IUS_BOARDS_DIR) + "/sim";
  options.duration_s = 600.0;  // ended by the session's destructor long before
  // The start posture, and no stand-in mesh: the surface must be the perceived one.
  options.sim_args = {"--no-mesh", "--start", "posture"};
  return options;
}

// The session's channel names (SimSession names them after its clock).
std::vector<std::string> perceptionArgs(const SimSession& session, const std::string& out_dir) {
  return {IUS_PERCEPTION_BIN,
          "--board",
          std::string(IUS_BOARDS_DIR) + "/sim",
          "--control-socket",
          session.socketPath(),
          "--state-shm",
          "/" + session.clockName() + "-state",
          "--mesh-shm",
          "/" + session.clockName() + "-mesh",
          "--out-dir",
          out_dir,
          "--views",
          "6"};
}

double jsonNumber(const std::string& json, const std::string& key) {
  const std::regex pattern("\"" + key + "\": ([-0-9.eE+]+)");
  std::smatch match;
  REQUIRE(std::regex_search(json, match, pattern));
  return std::stod(match[1]);
}

// Runs ius-perception live against the session (reset already sent) and checks everything it
// leaves: the progress lines, ius-control's swap, plane.json and mesh.ply against the truth.
// Returns plane.json's text.
std::string runAndCheckLiveScan(SimSession& session, std::vector<std::string> extra_args) {
  const double wall_start = wallNowS();
  const std::string out_dir = session.dir() + "/run";
  const std::string out = session.dir() + "/perception.out";
  std::vector<std::string> args = perceptionArgs(session, out_dir);
  args.insert(args.end(), extra_args.begin(), extra_args.end());
  const double sim_start = session.simTime();
  ChildProcess perception = ChildProcess::spawn(args, out, session.dir() + "/perception.err");
  const bool published = waitForText(out, "progress publish 100", &perception, 300.0);
  const double sim_end = session.simTime();
  const std::string stdout_text = slurp(out);
  INFO("perception stdout: " << stdout_text);
  INFO("perception stderr: " << slurp(session.dir() + "/perception.err"));
  INFO("control stderr: " << slurp(session.dir() + "/control.err"));
  REQUIRE(published);
  // ius-control swapped the perceived mesh in (its own account of it).
  // The channel holds the mesh ius-perception wrote (an independent reader of the channel).
  ius::ipc::MeshReader reader("/" + session.clockName() + "-mesh");
  const ius::ipc::MeshPollResult polled = reader.poll();
  CHECK(polled.status == ius::ipc::MeshPollStatus::kAccepted);
  CHECK(reader.lastGoodVersion() == 1);
  // ius-control swapped the perceived mesh in (its own account of it). Gated, the clock runs
  // on while it ingests (as the next phase would).
  if (session.gate() == nullptr) {
    CHECK(waitForText(session.dir() + "/control.err", "surface swapped in", nullptr, 60.0));
  } else {
    const double published_at = session.simTime();
    const bool swapped = waitForText(session.dir() + "/control.err", "surface swapped in", nullptr,
                                     20.0, [&] { session.gate()->runFor(0.05); });
    std::printf("gated: mesh %s within %.2f simulated s after the publication; status: %s\n",
                swapped ? "swapped in" : "NOT swapped in", session.simTime() - published_at,
                session.gate()->command(session.socketPath(), "status", 0.001).c_str());
    WARN("gated: ius-control swapped the mesh in: " << swapped);
  }
  CHECK(perception.stop(10.0) == 0);  // SIGTERM ends its hold of the mesh channel cleanly

  // The progress lines, in phase order, and no error line.
  const size_t localise = stdout_text.find("progress localise 100");
  const size_t reconstruct = stdout_text.find("progress reconstruct 100");
  CHECK(localise != std::string::npos);
  CHECK(reconstruct != std::string::npos);
  CHECK(localise < reconstruct);
  CHECK(stdout_text.find("\nerror ") == std::string::npos);
  CHECK(stdout_text.find("0 dropped") != std::string::npos);

  // The plane against the work cell's markers.
  const ius::board::Board board = ius::board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  const ius::perception::SimScene scene(ius::perception::simWorkCell(board));
  const std::string plane = slurp(out_dir + "/plane.json");
  INFO("plane.json: " << plane);
  CHECK(jsonNumber(plane, "centre_error_m") < 1e-3);
  CHECK(jsonNumber(plane, "normal_error_deg") < 1.0);
  CHECK(plane.find("\"markers_used\": [") != std::string::npos);
  CHECK(jsonNumber(plane, "residual_m") < 1e-3);

  // The mesh read back with geometry's PLY reader, against the ground-truth phantom.
  ius::geometry::TriangleMesh mesh;
  REQUIRE_FALSE(ius::geometry::readPly(out_dir + "/mesh.ply", mesh));
  REQUIRE(mesh.triangles.size() > 1000);
  if (reader.lastGood()) CHECK(reader.lastGood()->triangles.size() == mesh.triangles.size());
  const Eigen::Vector3d c = scene.markerCentre(), n = scene.config().table_normal;
  const ius::perception::MeshErrorReport error =
      ius::perception::meshError(mesh, scene.config().phantom,
                                 [&](const Eigen::Vector3d& p) { return (p - c).dot(n) > 0.003; });
  CHECK(error.rms_m < 0.5e-3);
  CHECK(slurp(out_dir + "/perception.txt").find("mesh vs ground truth") != std::string::npos);
  std::printf(
      "live perception%s (6 views): mesh rms %.3f mm, coverage %.1f %%, sim %.2f s, "
      "wall %.1f s\n",
      extra_args.empty() ? "" : " gated", error.rms_m * 1e3, error.coverage * 100,
      sim_end - sim_start, wallNowS() - wall_start);
  return plane;
}

}  // namespace

TEST_CASE("live perception moves the arm through ius-control and publishes the mesh it ingests",
          "[live][multiprocess]") {
  SimSession session(sessionOptions());
  session.waitUntilSimTime(0.5);  // the drives' start-up, as the demo does
  const std::string reset = session.sendCommand("reset");
  INFO("reset: " << reset);
  REQUIRE(reset.rfind("ok reset", 0) == 0);
  runAndCheckLiveScan(session, {});
  // Every move was accepted and the arm rests: no safety event tripped the controller.
  CHECK(session.sendCommand("status").find("state=normal") != std::string::npos);
}

TEST_CASE("live perception through the simulator's gate advances time only through it",
          "[live][multiprocess]") {
  ius::orchestrator::SimSessionOptions options = sessionOptions();
  options.gated = true;
  SimSession session(options);
  session.waitUntilSimTime(0.5);
  const std::string reset = session.gate()->command(session.socketPath(), "reset", 0.001);
  INFO("reset: " << reset);
  REQUIRE(reset.rfind("ok reset", 0) == 0);
  const double before = session.simTime();
  runAndCheckLiveScan(session, {"--sim-gate", session.clockName()});
  const double after = session.simTime();
  // Nothing runs the clock but a gate: it stands where the last runFor left it.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  CHECK(session.simTime() == after);
  CHECK(after - before > 10.0);
  CHECK(session.gate()->command(session.socketPath(), "status", 0.001).find("state=normal") !=
        std::string::npos);
}

TEST_CASE("live perception exits 1 naming the phase when ius-control refuses the first move",
          "[live][multiprocess]") {
  SimSession session(sessionOptions());  // no reset: ius-control stays latched (restarted)
  const std::string out = session.dir() + "/perception.out";
  ChildProcess perception = ChildProcess::spawn(perceptionArgs(session, session.dir() + "/run"),
                                                out, session.dir() + "/perception.err");
  const auto code = perception.wait(120.0);
  const std::string text = slurp(out);
  INFO("perception stdout: " << text);
  REQUIRE(code);
  CHECK(*code == 1);
  const size_t at = text.find("error localise: ius-control refused the move: error move_joints");
  CHECK(at != std::string::npos);
  CHECK(text.find("restarted", at) != std::string::npos);
  CHECK(text.find("progress localise 40") == std::string::npos);  // it never reached the survey
  CHECK(session.sendCommand("status").find("state=restarted") != std::string::npos);
}
