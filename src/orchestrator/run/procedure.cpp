#include "orchestrator/run/procedure.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <thread>

#include "board/board.hpp"
#include "control/core/move_timing.hpp"
#include "control/model/model_builder.hpp"
#include "control/safety/probe_speed_zone.hpp"
#include "control/scan_plan/chart_region.hpp"
#include "control/scan_plan/coverage_map.hpp"
#include "control/scan_plan/scan_pattern.hpp"
#include "geometry/ply_io.hpp"
#include "ipc/mesh_channel.hpp"
#include "ipc/openigtlink/igtl_server.hpp"
#include "orchestrator/orchestrator_error.hpp"
#include "orchestrator/run/control_link.hpp"
#include "orchestrator/run/phase_progress.hpp"
#include "orchestrator/run/run_record.hpp"
#include "orchestrator/run/scan_truth.hpp"
#include "orchestrator/run/telemetry_table.hpp"
#include "orchestrator/run/us_acquisition.hpp"
#include "orchestrator/sim_session.hpp"
#include "sim/bus_sim/phantom_scene.hpp"
#include "ultrasound/contact/image_guided_contact.hpp"

namespace ius::orchestrator {

namespace {

namespace fs = std::filesystem;

// Telemetry rows: every 4th control cycle (250 Hz at 1 kHz) is plenty for the figures and plots.
constexpr int kTelemetryEvery = 4;
// Scan frames: one per 25 ms of simulated time, 0.25 mm apart at 10 mm/s (the compounding grid's
// 0.3 mm wants about that).
constexpr double kScanFramePeriodS = 0.025;
// Thumbnails of the scan: one per this many frames (every contact frame is kept).
constexpr int kScanThumbnailEvery = 40;
constexpr double kWaitStepS = 0.02;
// Where the approach starts: this far over the perceived mesh's top, probe straight down; low,
// because far above a folded surface the closest point (and with it s and the normal) jumps.
constexpr double kAboveTopM = 0.006;
constexpr double kClearMarginM = 0.03;  // above the free-space zone's edge
// Figures' bounds (issue 13).
constexpr double kDRmsBoundMm = 0.5;
constexpr double kNormalErrorBoundDeg = 2.0;
constexpr double kCoverageBoundPct = 90.0;
constexpr double kMeshRmsBoundMm = 0.5;
constexpr double kInclusionBoundMm = 1.0;
constexpr double kWallBoundS = 60.0;

double wallNowS() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

std::string utcNow() {
  const std::time_t now = std::time(nullptr);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return text;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

Eigen::Isometry3d probePose(const ipc::RobotStateSample& s) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::Quaterniond(s.tcp_orientation[0], s.tcp_orientation[1],
                                     s.tcp_orientation[2], s.tcp_orientation[3])
                      .normalized()
                      .matrix();
  pose.translation() = Eigen::Vector3d(s.tcp_position[0], s.tcp_position[1], s.tcp_position[2]);
  return pose;
}

// One run: the processes, the record, the progress display and what the phases hand on.
class Procedure {
 public:
  Procedure(const ProcedureOptions& options, std::FILE* out)
      : options_(options),
        board_(board::loadBoard(options.board_dir)),
        robot_(model::buildModel(board_)),
        log_(std::fopen((options.run_dir / "run.log").c_str(), "a")),
        progress_(out, log_, options.terminal) {}
  ~Procedure() {
    if (log_ != nullptr) std::fclose(log_);
  }

  int run();

 private:
  void prepareFolder();
  void startSystem();
  std::string publishFolderMesh();
  // mesh.ply of the run folder into mesh_, and onto OpenIGTLink as the POLYDATA "Mesh".
  void loadPerceivedMesh();
  void stopSystem();
  // Runs `body` as the phase `name`: records it, shows it, turns an exception into a failed
  // phase (and a safe state) instead of an aborted run. Returns whether it succeeded.
  bool phase(const std::string& name, const std::function<std::string()>& body);
  void runPerception();
  void waitForIngest();
  std::string approach();
  std::string contact();
  std::string scan();
  std::string retract();
  std::string park();
  void safeState();
  // A joint move timed by core::planMoveDuration from the measured joints, as ius-control's
  // move check takes it; a refusal is reported with its reason, never retried.
  void moveJoints(const model::JointVector& q, const std::string& what);
  // To q directly, or through `via` when that is faster (planned durations).
  void moveJointsVia(const std::optional<model::JointVector>& via, const model::JointVector& q,
                     const std::string& what);
  model::JointVector measuredJoints() const;
  model::JointVector posture() const;
  // The TCP height at which the free-space speed holds over the tissue box, if the board has
  // one and tcp_z is below it.
  std::optional<double> clearHeight(double tcp_z) const;
  void acquireFrame(const std::string& stage, bool thumbnail, bool record);
  void finishFigures();
  void writeReport();
  ControlLink& link() { return *link_; }

  ProcedureOptions options_;
  board::Board board_;
  model::Model robot_;
  std::FILE* log_;
  PhaseProgress progress_;
  RunRecord record_;
  double wall_start_s_ = wallNowS();
  std::unique_ptr<SimSession> session_;
  std::unique_ptr<ControlLink> link_;
  ChildProcess perception_;
  std::unique_ptr<igtl::IgtlServer> igtl_;
  std::unique_ptr<ipc::MeshWriter> mesh_writer_;  // --phase scan: the folder's mesh
  geometry::TriangleMesh
      mesh_;  // the perceived mesh, once published  // --phase scan: the folder's mesh
  std::unique_ptr<UsAcquisition> us_;
  std::optional<scan_plan::ChartRegion> region_;
  scan_plan::ScanPattern pattern_;
  double scan_start_s_ = NAN, scan_end_s_ = NAN;
  bool in_contact_ = false;
  int scan_frames_ = 0;
};

void Procedure::prepareFolder() {
  fs::create_directories(options_.run_dir / "board");
  for (const auto& entry : fs::directory_iterator(options_.board_dir)) {
    if (entry.is_regular_file())
      fs::copy_file(entry.path(), options_.run_dir / "board" / entry.path().filename(),
                    fs::copy_options::overwrite_existing);
  }
  record_.board_dir = options_.board_dir;
  record_.board_name = board_.name;
  record_.command_line = options_.command_line;
  record_.seed = options_.seed;
  record_.started_utc = utcNow();
  const std::string region_text =
      options_.region.empty() ? board_.scan.pattern.region : options_.region;
  try {
    region_ = scan_plan::parseChartRegion(region_text);
  } catch (const std::exception& e) {
    throw OrchestratorError(
        std::string(options_.region.empty() ? "scan.pattern.region" : "--region") + " = '" +
        region_text + "': " + e.what());
  }
  record_.region = region_->polygon;
  scan_plan::PatternSpec spec = scan_plan::patternSpecFromBoard(board_);
  spec.overlap = options_.overlap >= 0.0 ? options_.overlap : board_.scan.pattern.overlap;
  spec.speed_m_s = options_.speed_m_s > 0.0 ? options_.speed_m_s : board_.scan.pattern.speed_m_s;
  const std::string kind = options_.pattern.empty() ? board_.scan.pattern.kind : options_.pattern;
  pattern_ = kind == "raster" ? scan_plan::planRaster(*region_, spec)
                              : scan_plan::planCoverage(*region_, spec);
  writeRunJson(options_.run_dir / "run.json", record_);
}

void Procedure::startSystem() {
  SimSessionOptions session;
  session.sim_binary = options_.sim_binary;
  session.control_binary = options_.control_binary;
  session.board_dir = options_.board_dir;
  session.duration_s = 0.0;  // until stopped: the gate decides how far the clock goes
  session.gated = true;
  session.control_period_s = 1.0 / board_.control.rate_hz;
  session.sim_args = {"--no-mesh", "--start", "posture"};
  session.control_args = {"--telemetry", options_.run_dir.string(), "--telemetry-every",
                          std::to_string(kTelemetryEvery)};
  session_ = std::make_unique<SimSession>(session);
  link_ = std::make_unique<ControlLink>(*session_->gate(), session_->socketPath(),
                                        1.0 / board_.control.rate_hz);
  if (options_.igtl_port >= 0) {
    igtl::IgtlServerOptions igtl_options;
    igtl_options.port = options_.igtl_port;
    igtl_ = std::make_unique<igtl::IgtlServer>(igtl_options);
    progress_.note("OpenIGTLink server on port " + std::to_string(igtl_->port()) +
                   " (3D Slicer: OpenIGTLinkIF, client to localhost)");
  }
  us_ = std::make_unique<UsAcquisition>(board_, options_.run_dir);
  if (igtl_) {
    us_->setFrameSink([this](const ultrasound::UsImage& image,
                             const Eigen::Isometry3d& base_T_image,
                             const Eigen::Isometry3d& base_T_probe, double t_s) {
      const cv::Mat view(image.height, image.width, CV_8UC1,
                         const_cast<std::uint8_t*>(image.pixels.data()));
      igtl_->sendTransform("Probe", base_T_probe, t_s);
      igtl_->sendImage("Image", view, image.spacing_x_m, image.spacing_y_m, base_T_image, t_s);
    });
  }
}

void Procedure::stopSystem() {
  if (!session_) return;
  if (perception_.running()) perception_.stop(5.0);
  // The operator's end of a run, at a known simulated time: `stop` through the gate (the
  // category-1 stop, against the live plant), torque off, then both processes end.
  const SessionOutcome outcome = session_->finish(60.0);
  if (outcome.control_exit != 0)
    progress_.note("ius-control exited with code " + std::to_string(outcome.control_exit));
}

bool Procedure::phase(const std::string& name, const std::function<std::string()>& body) {
  PhaseRecord p;
  p.name = name;
  p.sim_start_s = link_ ? link_->simTime() : 0.0;
  const double wall = wallNowS();
  progress_.begin(name);
  try {
    p.message = body();
    p.status = PhaseStatus::kOk;
  } catch (const std::exception& e) {
    p.status = PhaseStatus::kFailed;
    p.message = e.what();
  }
  p.sim_end_s = link_ ? link_->simTime() : 0.0;
  p.wall_s = wallNowS() - wall;
  progress_.end(p.status == PhaseStatus::kOk, p.message, p.sim_end_s - p.sim_start_s, p.wall_s);
  record_.phases.push_back(p);
  writeRunJson(options_.run_dir / "run.json", record_);
  return p.status == PhaseStatus::kOk;
}

void Procedure::acquireFrame(const std::string& stage, bool thumbnail, bool record) {
  const auto state = session_->robotState();
  if (!state) return;
  const StatusLine status = link().status();
  const double force = status.number("force");
  std::array<double, 6> wrench{};
  for (int i = 0; i < 6; ++i) wrench[i] = state->wrench[i];
  us_->acquire(probePose(*state), link().simTime(), stage, force, wrench, {}, thumbnail, record);
}

std::string Procedure::approach() {
  // From wherever the camera left it: the board's posture (probe down over the work cell), then
  // above the pattern's first point at the approach height.
  // Over the mesh's top, probe down: the perceived surface's normal there is near vertical, so
  // the probe starts within the orientation watch (the board's posture looks down at the work
  // cell, not necessarily along the normal under it).
  Eigen::Vector3d top(0, 0, -1e9);
  for (const Eigen::Vector3d& v : mesh_.vertices)
    if (v.z() > top.z()) top = v;
  if (mesh_.vertices.empty()) throw OrchestratorError("approach: no perceived mesh");
  const Eigen::Vector3d down(0, 0, -1);
  const model::JointVector above =
      sim::postureWithTcpAt(robot_, top + Eigen::Vector3d(0, 0, kAboveTopM), down, posture());
  // Possibly at the free-space speed down to where it ends (limits.free_space), then slowly the
  // rest: one smoothstep is held to the near-tissue speed over all of its way in the zone.
  std::optional<model::JointVector> via;
  if (const auto clear = clearHeight(top.z())) {
    via = sim::postureWithTcpAt(robot_, Eigen::Vector3d(top.x(), top.y(), *clear), down, posture());
  }
  moveJointsVia(via, above, "approach: the move over the mesh's top");
  progress_.update(40, "tare");
  link().runUntil(
      "approach: a verified F/T tare",
      [](const StatusLine& s) { return s.text("tare") == "verified"; }, kWaitStepS, 5.0);
  const Eigen::Vector2d first = pattern_.waypoints.front();
  // The probe's array across the pattern's lines, so its footprint sweeps the line spacing; the
  // array is symmetric, so the smaller of the two turns that do it.
  double psi = scan_plan::psiAcrossLines(pattern_.direction_rad);
  psi = std::remainder(psi, M_PI);
  char line[160];
  std::snprintf(line, sizeof(line), "approach %.6f %.6f %.6f %.6f", first.x(), first.y(),
                board_.scan.pattern.approach_height_m, psi);
  progress_.update(60, "over the first point");
  link().command(line);
  link().runUntil("approach", ControlLink::idle, kWaitStepS, 20.0);
  char message[96];
  std::snprintf(message, sizeof(message), "probe %.1f mm over (s1, s2) = (%.1f, %.1f) mm",
                board_.scan.pattern.approach_height_m * 1e3, first.x() * 1e3, first.y() * 1e3);
  return message;
}

std::optional<double> Procedure::clearHeight(double tcp_z) const {
  const board::FreeSpaceSpeed& zone = board_.limits.free_space;
  if (!zone.enabled) return std::nullopt;
  // Past the clearance, the planners' extra clearance and a sample spacing's worth.
  const double clear =
      zone.tissue_max.z() + zone.clearance_m + safety::kPlanningClearanceM + kClearMarginM;
  if (tcp_z >= clear) return std::nullopt;
  return clear;
}

model::JointVector Procedure::posture() const {
  model::JointVector q;
  for (int i = 0; i < 7; ++i) q[i] = board_.gains.nullspace.posture[i];
  return q;
}

model::JointVector Procedure::measuredJoints() const {
  const auto state = session_->robotState();
  if (!state) throw OrchestratorError("no robot state on the channel");
  model::JointVector q;
  for (int i = 0; i < 7; ++i) q[i] = state->q[i];
  return q;
}

void Procedure::moveJointsVia(const std::optional<model::JointVector>& via,
                              const model::JointVector& q, const std::string& what) {
  const model::JointVector from = measuredJoints();
  if (via) {
    const double direct = core::planMoveDuration(robot_, board_.limits, from, q);
    const double through = core::planMoveDuration(robot_, board_.limits, from, *via) +
                           core::planMoveDuration(robot_, board_.limits, *via, q);
    if (through < direct) moveJoints(*via, what + " (via the free-space zone's edge)");
  }
  moveJoints(q, what);
}

void Procedure::moveJoints(const model::JointVector& q, const std::string& what) {
  // Timed from where the arm is, as ius-control's move check will take it (core::MoveTiming):
  // a refusal is then a real one, reported with its reason.
  const double duration = core::planMoveDuration(robot_, board_.limits, measuredJoints(), q);
  const std::string line = core::moveJointsLine(q, duration);
  const std::string reply =
      session_->gate()->command(session_->socketPath(), line, 1.0 / board_.control.rate_hz);
  if (reply.rfind("ok", 0) != 0)
    throw ControlRefused(what + ": ius-control refused `" + line + "`: " + reply);
  // A joint move is not a setpoint queue: it is over after its duration, once the arm rests.
  link().run(duration);
  link().runUntil(
      what + " (the arm at rest)",
      [&](const StatusLine&) {
        const auto rest = session_->robotState();
        if (!rest) return false;
        for (double qdot : rest->qdot)
          if (std::abs(qdot) > 0.01) return false;
        return true;
      },
      kWaitStepS, 5.0);
}

std::string Procedure::contact() {
  const board::UsContact& params = board_.ultrasound->contact;
  ultrasound::ContactState state;
  state.d_d =
      board_.ultrasound->simulation ? board_.ultrasound->simulation->coupling_gap_m * 2.0 : 0.001;
  char line[64];
  std::snprintf(line, sizeof(line), "contact %.6f", state.d_d);
  link().command(line);
  in_contact_ = true;
  int frames = 0;
  while (state.phase == ultrasound::ContactPhase::kRamping) {
    link().run(params.frame_period_s);
    const StatusLine status = link().status();
    if (status.text("state") != "normal")
      throw ControlRefused("ius-control is in state " + status.text("state"));
    const bool settled = ControlLink::idle(status);
    const auto sample = session_->robotState();
    if (!sample) throw OrchestratorError("no robot state");
    const double force = status.number("force");
    std::array<double, 6> wrench{};
    for (int i = 0; i < 6; ++i) wrench[i] = sample->wrench[i];
    const double quality = us_->acquire(probePose(*sample), link().simTime(), "contact", force,
                                        wrench, {}, true, false);
    ++frames;
    const ultrasound::ContactState next =
        ultrasound::stepContact(params, state, {quality, force, settled});
    progress_.update(std::min(95.0, 100.0 * quality / params.confidence_threshold),
                     "d_d " + std::to_string(next.d_d * 1e3).substr(0, 5) + " mm, image " +
                         std::to_string(quality).substr(0, 5));
    if (next.d_d != state.d_d) {
      std::snprintf(line, sizeof(line), "contact %.6f", next.d_d);
      link().command(line);
    }
    state = next;
  }
  if (state.phase == ultrasound::ContactPhase::kFailed) {
    throw OrchestratorError(std::string("image-guided contact failed: ") +
                            ultrasound::toString(state.failure) + " at d_d " +
                            std::to_string(state.d_d * 1e3) + " mm after " +
                            std::to_string(frames) + " images");
  }
  // The scan's depth: the board's margin past the depth the image chose (never past the force
  // limit's depth: the monitor watches it every cycle regardless).
  const double scan_d_d = state.d_d - board_.scan.pattern.press_m;
  std::snprintf(line, sizeof(line), "contact %.6f", scan_d_d);
  link().command(line);
  link().runUntil("contact: settling", ControlLink::idle, kWaitStepS, 5.0);
  char summary[200];
  std::snprintf(summary, sizeof(summary),
                "image threshold reached at d_d %.2f mm after %d images; scanning at %.2f mm",
                state.d_d * 1e3, frames, scan_d_d * 1e3);
  return summary;
}

std::string Procedure::scan() {
  scan_start_s_ = link().simTime();
  const std::vector<std::string> lines = scan_plan::pathCommandLines(pattern_);
  for (const std::string& line : lines) link().command(line);
  const double expected_s = pattern_.length_m / pattern_.speed_m_s;
  int frame = 0;
  link().runUntil("scan", ControlLink::idle, kScanFramePeriodS, expected_s * 2.0 + 10.0, [&] {
    acquireFrame("scan", frame % kScanThumbnailEvery == 0, true);
    ++frame;
    progress_.update(100.0 * (link().simTime() - scan_start_s_) / expected_s,
                     std::to_string(frame) + " frames");
  });
  scan_end_s_ = link().simTime();
  scan_frames_ = frame;
  char summary[160];
  std::snprintf(summary, sizeof(summary), "%d lines, %.0f mm at %.0f mm/s, %d frames",
                pattern_.lines, pattern_.length_m * 1e3, pattern_.speed_m_s * 1e3, frame);
  return summary;
}

std::string Procedure::retract() {
  const Eigen::Vector2d last = pattern_.waypoints.back();
  char line[128];
  std::snprintf(line, sizeof(line), "approach %.6f %.6f %.6f", last.x(), last.y(),
                board_.scan.pattern.retract_height_m);
  link().command(line);
  link().runUntil("retract", ControlLink::idle, kWaitStepS, 20.0);
  in_contact_ = false;
  return "probe " + std::to_string(board_.scan.pattern.retract_height_m * 1e3).substr(0, 4) +
         " mm off the surface";
}

std::string Procedure::park() {
  // Possibly slowly up out of the near-tissue zone, then at the free-space speed to the posture.
  std::optional<model::JointVector> via;
  if (const auto state = session_->robotState()) {
    const Eigen::Isometry3d probe = probePose(*state);
    if (const auto clear = clearHeight(probe.translation().z())) {
      const Eigen::Vector3d up(probe.translation().x(), probe.translation().y(), *clear);
      via = sim::postureWithTcpAt(robot_, up, probe.linear().col(2), measuredJoints());
    }
  }
  moveJointsVia(via, posture(), "park");
  link().command("hold");
  return "at the board's posture, holding";
}

void Procedure::safeState() {
  // After a failed phase: lift off if the probe may be in contact, then park; if ius-control
  // refuses (a latched stop), it already holds the arm safely and the run ends there.
  try {
    if (in_contact_) retract();
  } catch (const std::exception& e) {
    progress_.note(std::string("safe state: retract: ") + e.what());
  }
  try {
    park();
  } catch (const std::exception& e) {
    progress_.note(std::string("safe state: park: ") + e.what());
  }
}

void Procedure::runPerception() {
  // ius-perception drives these phases itself (its moves go through ius-control and the gate);
  // its `progress <phase> <pct> <text>` lines are shown as ours, `error <phase>: <cause>` fails
  // the phase.
  const fs::path out = options_.run_dir / "perception.out";
  const fs::path err = options_.run_dir / "perception.err";
  perception_ =
      ChildProcess::spawn({options_.perception_binary, "--board", options_.board_dir,
                           "--control-socket", session_->socketPath(), "--state-shm",
                           session_->stateShm(), "--mesh-shm", session_->meshShm(), "--sim-gate",
                           session_->clockName(), "--out-dir", options_.run_dir.string(), "--views",
                           std::to_string(options_.views), "--seed", std::to_string(options_.seed)},
                          out.string(), err.string());
  std::string current;
  PhaseRecord p;
  double wall = wallNowS();
  std::size_t consumed = 0;
  bool published = false, failed = false;
  auto close = [&](PhaseStatus status, const std::string& message) {
    if (current.empty()) return;
    p.status = status;
    p.message = message;
    p.sim_end_s = link().simTime();
    p.wall_s = wallNowS() - wall;
    progress_.end(status == PhaseStatus::kOk, message, p.sim_end_s - p.sim_start_s, p.wall_s);
    record_.phases.push_back(p);
    writeRunJson(options_.run_dir / "run.json", record_);
    current.clear();
  };
  auto open = [&](const std::string& name) {
    current = name;
    p = PhaseRecord{};
    p.name = name;
    p.sim_start_s = link().simTime();
    wall = wallNowS();
    progress_.begin(name);
  };
  open("localise");
  std::string last_text;
  while (!published && !failed) {
    const std::string text = slurp(out);
    std::size_t eol;
    while ((eol = text.find('\n', consumed)) != std::string::npos) {
      const std::string line = text.substr(consumed, eol - consumed);
      consumed = eol + 1;
      std::istringstream words(line);
      std::string kind, name;
      words >> kind >> name;
      if (kind == "progress") {
        double pct = 0.0;
        words >> pct;
        std::string rest;
        std::getline(words, rest);
        if (!rest.empty() && rest[0] == ' ') rest.erase(0, 1);
        if (name != current) {
          close(PhaseStatus::kOk, last_text);
          open(name);
        }
        last_text = rest;
        progress_.update(pct, rest);
        if (name == "publish" && pct >= 100.0) published = true;
      } else if (kind == "error") {
        if (!name.empty() && name.back() == ':') name.pop_back();
        if (name != current) {
          close(PhaseStatus::kOk, last_text);
          open(name);
        }
        std::string rest;
        std::getline(words, rest);
        close(PhaseStatus::kFailed, "ius-perception:" + rest);
        failed = true;
        break;
      }
    }
    if (published || failed) break;
    if (const auto code = perception_.poll()) {
      close(PhaseStatus::kFailed, "ius-perception exited with code " + std::to_string(*code) +
                                      ": " + slurp(err).substr(0, 400));
      failed = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (failed) {
    safeState();
    return;
  }
  // The mesh is on the channel: ius-control checks it and builds its surface off the RT thread,
  // with the clock held, so the RT loop takes it at a known cycle.
  try {
    progress_.update(100, "ius-control ingesting the mesh");
    waitForIngest();
    link().run(0.05);
    loadPerceivedMesh();
    close(PhaseStatus::kOk, last_text + "; ius-control took the mesh into the RT loop");
  } catch (const std::exception& e) {
    close(PhaseStatus::kFailed, e.what());
    safeState();
  }
}

void Procedure::waitForIngest() {
  // The clock is held: ius-control's ingest thread checks the mesh and builds the surface in
  // wall time, and the RT loop takes it at the next cycle the gate lets run.
  const double deadline = wallNowS() + 60.0;
  while (wallNowS() < deadline) {
    if (link().status().number("meshes") >= 1.0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string err = slurp(fs::path(session_->dir()) / "control.err");
  throw OrchestratorError("ius-control did not take the perceived mesh within 60 s; its log: " +
                          err.substr(err.size() > 600 ? err.size() - 600 : 0));
}

void Procedure::finishFigures() {
  const TelemetryTable telemetry = TelemetryTable::read(options_.run_dir / "telemetry.csv");
  const ScanTruth truth =
      measureAgainstPhantom(telemetry, us_->phantom(), board_, scan_start_s_, scan_end_s_);
  const double contact_limit = board_.limits.force.contact_limit_n;
  record_.setFigure({"demo_max_force_n", truth.max_force_n, "N", "<=", contact_limit * 1.1});
  record_.setFigure({"demo_contact_force_n", truth.contact_force_n, "N", "", 0.0});
  record_.setFigure({"demo_d_rms_mm", truth.d_rms_m * 1e3, "mm", "<=", kDRmsBoundMm});
  record_.setFigure({"demo_d_setpoint_rms_mm", truth.d_setpoint_rms_m * 1e3, "mm", "", 0.0});
  record_.setFigure(
      {"demo_normal_err_deg_rms", truth.normal_error_rms_deg, "deg", "<=", kNormalErrorBoundDeg});
  // Coverage: the probe footprint swept while in contact during the scan, on the chart.
  scan_plan::CoverageMap coverage(*region_, 0.5e-3, scan_plan::footprintFromBoard(board_));
  const auto& t = telemetry.column("t_s");
  const auto& s1 = telemetry.column("s1");
  const auto& s2 = telemetry.column("s2");
  const auto& in_contact = telemetry.column("in_contact");
  const auto& psi = telemetry.column("psi_d");
  for (std::size_t r = 0; r < telemetry.rows(); ++r) {
    if (t[r] < scan_start_s_ || t[r] > scan_end_s_ || in_contact[r] < 0.5) {
      coverage.endStroke();
      continue;
    }
    // The probe's lateral (array) axis lies at chart angle -psi.
    coverage.addPose(s1[r], s2[r], std::isfinite(psi[r]) ? -psi[r] : 0.0);
  }
  coverage.writePgm((options_.run_dir / "coverage.pgm").string());
  coverage.writeJson((options_.run_dir / "coverage.json").string());
  record_.setFigure({"demo_coverage_pct", coverage.coveragePct(), "%", ">=", kCoverageBoundPct});
  // The perceived mesh against the ground truth, measured here (not taken from perception).
  record_.setFigure(
      {"demo_mesh_rms_mm", meshErrorRms(mesh_, us_->phantom()) * 1e3, "mm", "<=", kMeshRmsBoundMm});
  us_->writeFrames();
  const CompoundingOutcome compounded = us_->finish();
  record_.setFigure({"demo_inclusion_centroid_error_mm_max", compounded.centroid_error_max_m * 1e3,
                     "mm", "<=", kInclusionBoundMm});
  record_.setFigure({"demo_us_frames", static_cast<double>(compounded.frames), "count", "", 0.0});
  for (const ultrasound::InclusionScore& score : compounded.inclusions.inclusions) {
    if (score.true_voxels == 0) continue;
    char line[256];
    std::snprintf(line, sizeof(line),
                  "inclusion %s: %.1f mm across, %.0f %% observed, %s, centroid error %.2f mm, "
                  "Dice %.2f",
                  us_->phantom().inclusion(score.inclusion).name.c_str(),
                  score.equivalent_diameter_m * 1e3, score.observed_fraction * 100.0,
                  score.found ? (score.dark ? "found (dark)" : "found") : "NOT found",
                  score.centroid_error_m * 1e3, score.dice);
    progress_.note(line);
  }
}

void Procedure::writeReport() {
  if (options_.report_script.empty()) return;
  ChildProcess report = ChildProcess::spawn(
      {"/usr/bin/python3", options_.report_script, options_.run_dir.string()},
      (options_.run_dir / "report.out").string(), (options_.run_dir / "report.err").string());
  const auto code = report.wait(120.0);
  if (code && *code == 0) {
    progress_.note("report: " + (options_.run_dir / "report.html").string());
  } else {
    progress_.note("report: ius-report failed: " + slurp(options_.run_dir / "report.err"));
  }
}

void Procedure::loadPerceivedMesh() {
  const fs::path path = options_.run_dir / "mesh.ply";
  if (const auto error = geometry::readPly(path.string(), mesh_))
    throw OrchestratorError(path.string() + ": " + *error + " (run the perception phases first)");
  if (!igtl_) return;
  std::vector<std::array<int, 3>> triangles(mesh_.triangles.size());
  for (std::size_t i = 0; i < triangles.size(); ++i)
    triangles[i] = {mesh_.triangles[i][0], mesh_.triangles[i][1], mesh_.triangles[i][2]};
  igtl_->sendPolyData("Mesh", mesh_.vertices, triangles, link().simTime());
}

std::string Procedure::publishFolderMesh() {
  // `--phase scan` on an existing run: the folder's perceived mesh goes onto the mesh channel as
  // ius-perception would publish it (never the ground truth).
  loadPerceivedMesh();
  mesh_writer_ = std::make_unique<ipc::MeshWriter>(session_->meshShm());
  if (const auto error = mesh_writer_->publish(mesh_))
    throw OrchestratorError("mesh channel " + session_->meshShm() + ": " + *error);
  progress_.update(50, "ius-control ingesting mesh.ply");
  waitForIngest();
  link().run(0.05);
  return (options_.run_dir / "mesh.ply").string() + " (" + std::to_string(mesh_.triangles.size()) +
         " triangles) taken into the RT loop";
}

int Procedure::run() {
  const std::string& group = options_.phase;
  const bool perception = group == "all" || group == "perception" || group == "localise" ||
                          group == "reconstruct" || group == "publish";
  const bool scanning = group == "all" || group == "scan" || group == "approach" ||
                        group == "contact" || group == "retract" || group == "park";
  if (group != "all" && fs::exists(options_.run_dir / "run.json")) {
    // One phase group on an existing run: its earlier phases stay on record.
    record_ = readRunJson(options_.run_dir / "run.json");
    std::erase_if(record_.phases, [&](const PhaseRecord& p) {
      const bool of_perception =
          p.name == "localise" || p.name == "reconstruct" || p.name == "publish";
      // A scan group's own phases (load_mesh included) are replaced; perception's stay.
      return p.name == "reset" || (perception && of_perception) || (scanning && !of_perception);
    });
    record_.figures.clear();
  }
  prepareFolder();
  if (!perception && !scanning) {  // the report alone
    writeReport();
    return 0;
  }
  startSystem();
  bool ok = phase("reset", [&] {
    // The drives report once their first PDOs are in: half a second of simulated time.
    link().run(0.5);
    link().command("reset");
    link().command("hold");
    return std::string("drives enabled, holding");
  });
  if (ok && perception) {
    runPerception();
    ok = record_.phase("publish") && record_.phase("publish")->status == PhaseStatus::kOk;
  } else if (ok) {
    ok = phase("load_mesh", [&] { return publishFolderMesh(); });
  }
  if (ok && !scanning) ok = phase("park", [&] { return park(); });
  for (const auto& [name, body] : std::vector<std::pair<std::string, std::function<std::string()>>>{
           {"approach", [&] { return approach(); }},
           {"contact", [&] { return contact(); }},
           {"scan", [&] { return scan(); }},
           {"retract", [&] { return retract(); }},
           {"park", [&] { return park(); }}}) {
    if (!ok || !scanning) break;
    ok = phase(name, body);
    if (!ok) safeState();
  }
  const double sim_end = link_ ? link_->simTime() : 0.0;
  stopSystem();
  record_.setFigure({"demo_sim_s", sim_end, "s", "", 0.0});
  if (ok && scanning) {
    try {
      finishFigures();
    } catch (const std::exception& e) {
      ok = false;
      progress_.note(std::string("figures: ") + e.what());
    }
  }
  record_.setFigure({"demo_wall_s", wallNowS() - wall_start_s_, "s", "<=", kWallBoundS});
  writeRunJson(options_.run_dir / "run.json", record_);
  writeReport();
  // The figures as `name value unit` lines, a failed bound flagged after them.
  for (const FigureRecord& f : record_.figures) {
    char line[256];
    std::snprintf(line, sizeof(line), "%s %.6g %s%s%s", f.name.c_str(), f.value, f.unit.c_str(),
                  f.ok() ? "" : "   OUT OF BOUNDS: ", f.ok() ? "" : f.boundText().c_str());
    progress_.note(line);
  }
  for (const PhaseRecord& p : record_.phases) {
    if (p.status == PhaseStatus::kFailed)
      progress_.note("FAILED phase " + p.name + ": " + p.message);
  }
  return ok && record_.allFiguresOk() ? 0 : 1;
}

}  // namespace

int runProcedure(const ProcedureOptions& options, std::FILE* out) {
  fs::create_directories(options.run_dir);
  Procedure procedure(options, out);
  return procedure.run();
}

}  // namespace ius::orchestrator
