#include "harness/lockstep_runner.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

#include "board/board.hpp"
#include "control/runtime/command_parser.hpp"
#include "harness/board_variant.hpp"
#include "harness/harness_rig.hpp"
#include "harness/mesh_faults.hpp"

namespace ius::harness {

namespace {

double wallNowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double residentKb() {
  std::ifstream statm("/proc/self/statm");
  long size = 0, resident = 0;
  statm >> size >> resident;
  return static_cast<double>(resident) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1024.0;
}

std::string format(const char* fmt, double value) {
  char text[64];
  std::snprintf(text, sizeof text, fmt, value);
  return text;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// "1234567us": the fault spec wants a unit, and integers stay exact.
std::string specTime(double seconds) {
  return std::to_string(std::llround(std::max(0.0, seconds) * 1e6)) + "us";
}

// The fault-spec rule of a CAN step, its times relative to the injector's creation.
std::string canRule(const Step& step, double at_from_io_s, std::uint64_t seed) {
  const double p = step.value > 0 ? step.value : 1.0;
  std::string rule;
  if (step.fault == "can_drop") {
    rule = "drop=" + format("%.6g", p);
  } else if (step.fault == "can_duplicate") {
    rule = "duplicate=" + format("%.6g", p);
  } else if (step.fault == "can_corrupt") {
    rule = "corrupt=" + format("%.6g", p);
  } else if (step.fault == "can_reorder") {
    rule = "reorder=" + format("%.6g", p);
  } else if (step.fault == "can_delay") {
    rule = "delay=" + specTime(step.value > 0 ? step.value : 0.002);
  } else if (step.fault == "can_busoff") {
    return "busoff=" + specTime(at_from_io_s) +
           (step.duration_s > 0 ? ",for=" + specTime(step.duration_s) : "");
  } else if (step.fault == "can_silent") {
    return "silent=" + specTime(at_from_io_s) +
           (step.duration_s > 0 ? ",for=" + specTime(step.duration_s) : "") +
           (step.detail.empty() ? "" : "@" + step.detail);
  } else if (step.fault == "can_babble") {
    rule = "babble=" + (step.detail.empty() ? std::string("0x001") : step.detail) +
           ",period=" + specTime(step.value > 0 ? step.value : 100e-6);
    rule += ",at=" + specTime(at_from_io_s);
    if (step.duration_s > 0) rule += ",for=" + specTime(step.duration_s);
    return rule;
  }
  rule += ",seed=" + std::to_string(seed) + ",at=" + specTime(at_from_io_s);
  if (step.duration_s > 0) rule += ",for=" + specTime(step.duration_s);
  if (!step.detail.empty()) rule += "@" + step.detail;
  return rule;
}

int axisIndex(const std::string& axis) {
  static const std::map<std::string, int> index{{"fx", 0}, {"fy", 1}, {"fz", 2},
                                                {"tx", 3}, {"ty", 4}, {"tz", 5}};
  return index.at(axis);
}

std::string statusLine(HarnessRig& rig) {
  const core::ControlCore& core = rig.core();
  std::string line = "status state=" + std::string(core.restarted() ? "restarted" : "normal");
  line += " safety=" + std::string(safety::toString(core.safetyData().state));
  if (core.safetyData().state != safety::SafetyState::kNormal) {
    line += " cause=" + std::string(safety::toString(core.safetyData().cause));
  }
  line += " mode=" + std::string(runtime::toString(core.mode()));
  line += " torque=" + std::string(rig.output().torque_enabled ? "on" : "off");
  line += " drives=" + std::string(rig.io().drivesEnabled() ? "enabled" : "disabled");
  line += " force=" + format("%.3f", rig.output().normal_force_n);
  line += " tare=" + std::string(core::toString(core.tare()));
  return line;
}

struct Snapshot {
  safety::SafetyState safety;
  runtime::CommandType mode;
  bool restarted;
  bool torque;
  bool operator==(const Snapshot& o) const {
    return safety == o.safety && mode == o.mode && restarted == o.restarted && torque == o.torque;
  }
};

Snapshot snapshot(HarnessRig& rig) {
  return {rig.core().safetyData().state, rig.core().mode(), rig.core().restarted(),
          rig.output().torque_enabled};
}

// Loads the scenario's board (a variant if it edits one) and builds what ius-control builds
// from it at start-up (model, controller, safety monitor: the ControlCore).
board::Board loadScenarioBoard(const Scenario& s, const RunContext& context) {
  const std::filesystem::path source = std::filesystem::path(context.source_dir) / s.board_dir;
  if (s.board_edits.empty()) return board::loadBoard(source);
  const std::filesystem::path variant =
      std::filesystem::path(context.scratch_dir) / ("board-" + s.name);
  std::filesystem::remove_all(variant);
  writeBoardVariant(source, s.board_edits, variant);
  return board::loadBoard(variant);
}

bool eventMatches(const EventExpectation& e, const safety::Event& event) {
  if (e.kind != safety::toString(event.watch)) return false;
  if (e.limit && std::abs(*e.limit - event.limit) > 1e-6 * std::max(1.0, std::abs(*e.limit)))
    return false;
  if (e.value_min && !(event.value >= *e.value_min)) return false;
  if (e.value_max && !(event.value <= *e.value_max)) return false;
  return true;
}

void judgeBoardRefusal(const Scenario& s, const RunContext& context, ScenarioResult& r) {
  try {
    const board::Board board = loadScenarioBoard(s, context);
    surface::SurfaceSlot slot;
    core::ControlCore core(board, &slot);
    r.expect(false, "the board was accepted (loader and control core); expected a refusal naming " +
                        s.expect.board_error_contains.front());
  } catch (const std::exception& e) {
    const std::string message = e.what();
    r.notes.push_back("refused: " + message);
    r.expect(message.find('\n') == std::string::npos, "the refusal is more than one line");
    for (const std::string& part : s.expect.board_error_contains) {
      r.expect(contains(message, part), "the refusal does not name '" + part + "': " + message);
    }
  }
}

}  // namespace

ScenarioResult runLockstep(const Scenario& s, const RunContext& context) {
  ScenarioResult r = resultFor(s);
  const double wall_start = wallNowS();
  if (!s.expect.board_error_contains.empty()) {
    judgeBoardRefusal(s, context, r);
    r.wall_s = wallNowS() - wall_start;
    r.passed = r.failures.empty();
    return r;
  }
  board::Board board;
  try {
    board = loadScenarioBoard(s, context);
  } catch (const std::exception& e) {
    r.expect(false, std::string("the board was refused: ") + e.what());
    r.wall_s = wallNowS() - wall_start;
    return r;
  }
  if (s.coarse_tissue && board.plant) {
    board.plant->tissue.samples_length = 10;  // same stiffness per area, a third of the samples
    board.plant->tissue.samples_width = 3;
  }

  // Control-side CAN faults go into the injector's spec. Its time zero is the CanRobotIo's
  // creation, which is also the scenario's time zero (start-up runs inside the first steps).
  std::string spec;
  bool mesh_path = false;
  for (const Step& step : s.timeline) {
    if (step.fault.rfind("can_", 0) == 0) {
      spec += (spec.empty() ? "" : ";") + canRule(step, step.at_s, s.seed);
    }
    if (step.fault == "mesh_publish") mesh_path = true;
  }
  HarnessRigOptions options;
  options.control_faults = spec;
  if (mesh_path) {
    options.mesh_shm = "/ius-harness-" + std::to_string(getpid()) + "-" + s.name;
  }
  std::unique_ptr<HarnessRig> rig_holder;
  try {
    rig_holder = std::make_unique<HarnessRig>(board, options);
    rig_holder->startup();
  } catch (const std::exception& e) {
    r.expect(false, std::string("the rig did not start: ") + e.what());
    r.wall_s = wallNowS() - wall_start;
    return r;
  }
  HarnessRig& rig = *rig_holder;
  const double t_zero = rig.ioCreatedAtS();
  if (!spec.empty()) r.notes.push_back("CAN fault spec: " + spec);
  const runtime::CommandLimits limits = runtime::commandLimitsFromBoard(board);
  const double period_s = 1.0 / board.control.rate_hz;
  const geometry::TriangleMesh dome = rig.scene().mesh;

  // Scheduled fault ends and per-cycle fault actions.
  struct Pending {
    double at_s;
    std::function<void()> action;
  };
  std::vector<Pending> later;
  std::function<void()> per_cycle;  // e.g. an F/T drift ramp
  std::array<double, 6> ft_offset{};
  int overrun_cycles_left = 0;

  // A command waiting for its deferred result.
  struct Waiting {
    std::size_t step = 0;
    Snapshot before{};
  };
  std::optional<Waiting> waiting;

  std::int64_t fault_cycle = -1;
  std::vector<std::int64_t> command_cycles;
  std::size_t next_step = 0;
  double peak_true_force = 0.0, peak_monitor_force = 0.0;
  double peak_torque_ratio = 0.0;  // commanded |tau_j| / torque_max_j, the largest
  std::int64_t first_abnormal_cycle = -1, first_safe_cycle = -1;
  double rss_warm_kb = -1.0, rss_peak_kb = 0.0;
  const double warmup_s = s.expect.warmup_s.value_or(60.0);
  std::size_t mesh_swaps_seen = 0;
  double min_force_after_contact = 1e9;
  (void)min_force_after_contact;

  auto reply = [&](std::size_t index, const std::string& text, const Snapshot& before) {
    const Step& step = s.timeline[index];
    r.replies.push_back(format("%.3f", step.at_s) + " " + step.command + " -> " + text);
    if (context.verbose)
      std::fprintf(stderr, "  [%.3f] %s -> %s\n", step.at_s, step.command.c_str(), text.c_str());
    if (step.reply_prefix) {
      r.expect(text.rfind(*step.reply_prefix, 0) == 0, "reply to '" + step.command + "' is '" +
                                                           text + "', expected it to start with '" +
                                                           *step.reply_prefix + "'");
    }
    for (const std::string& part : step.reply_contains) {
      r.expect(contains(text, part),
               "reply to '" + step.command + "' is '" + text + "', expected '" + part + "' in it");
    }
    if (step.state_unchanged) {
      r.expect(snapshot(rig) == before,
               "'" + step.command + "' changed the state: " + statusLine(rig));
    }
  };

  auto applyStep = [&](std::size_t index) {
    const Step& step = s.timeline[index];
    if (!step.command.empty()) {
      const Snapshot before = snapshot(rig);
      command_cycles.push_back(rig.cycles());
      if (step.command == "stop") {
        rig.requestStop();
        reply(index, "ok stop", before);
        return;
      }
      if (step.command == "status") {
        reply(index, statusLine(rig), before);
        return;
      }
      // move_joints_rel <joint 1..7> <delta rad> <duration s>: a harness shorthand for a
      // move_joints from the measured posture (the line sent is the real command).
      std::string line = step.command;
      if (line.rfind("move_joints_rel ", 0) == 0) {
        std::istringstream words(line.substr(16));
        int joint = 0;
        double delta = 0.0, duration = 0.0;
        words >> joint >> delta >> duration;
        model::JointVector q = rig.sim().plant().state().q;
        if (joint >= 1 && joint <= 7) q[joint - 1] += delta;
        line = "move_joints";
        for (int i = 0; i < 7; ++i) line += " " + format("%.6f", q[i]);
        line += " " + format("%.6g", duration);
      }
      const runtime::CommandParse parsed = runtime::parseCommand(line, limits);
      if (!parsed.command) {
        reply(index, "error " + parsed.error, before);
        return;
      }
      if (waiting) {
        reply(index, "error busy: a deferred command is still pending", before);
        return;
      }
      const core::ApplyOutcome outcome = rig.apply(*parsed.command);
      if (outcome.pending) {
        waiting = Waiting{index, before};
      } else {
        reply(index, runtime::describeCommandResult(outcome.result), before);
      }
      return;
    }
    if (fault_cycle < 0) fault_cycle = rig.cycles();
    if (context.verbose) std::fprintf(stderr, "  [%.3f] fault %s\n", step.at_s, step.fault.c_str());
    const double end_s = step.duration_s > 0 ? step.at_s + step.duration_s : -1.0;
    auto until = [&](std::function<void()> undo) {
      if (end_s > 0) later.push_back({end_s, std::move(undo)});
    };
    const std::string& f = step.fault;
    if (f.rfind("can_", 0) == 0) {
      return;  // in the injector's spec from the start, timed by it
    } else if (f == "drive_silent") {
      rig.sim().drive(step.joint).setSilent(true);
      until([&rig, j = step.joint] { rig.sim().drive(j).setSilent(false); });
    } else if (f == "drive_fault") {
      rig.sim()
          .drive(step.joint)
          .raiseFault(static_cast<std::uint16_t>(step.value > 0 ? step.value : 0x2310));
    } else if (f == "estop") {
      for (int j = 0; j < rig.sim().driveCount(); ++j) rig.sim().drive(j).raiseFault(0x5441);
    } else if (f == "encoder_jump") {
      const board::Drive& d = board.drives[step.joint];
      const double counts =
          step.value * d.gear_ratio * d.encoder_counts_per_rev / (2 * M_PI) * d.direction;
      rig.sim().drive(step.joint).setPositionOffset(static_cast<std::int32_t>(std::lround(counts)));
      until([&rig, j = step.joint] { rig.sim().drive(j).setPositionOffset(0); });
    } else if (f == "encoder_stuck") {
      rig.sim().drive(step.joint).setFeedbackFrozen(true);
      until([&rig, j = step.joint] { rig.sim().drive(j).setFeedbackFrozen(false); });
    } else if (f == "encoder_stale") {
      rig.sim().drive(step.joint).setPdoSilent(true);
      until([&rig, j = step.joint] { rig.sim().drive(j).setPdoSilent(false); });
    } else if (f == "ft_spike" || f == "ft_bias_jump" || f == "ft_saturate") {
      const double magnitude = step.value != 0 ? step.value : (f == "ft_saturate" ? 200.0 : 10.0);
      const double length = f == "ft_spike" && step.duration_s <= 0 ? 0.005 : step.duration_s;
      ft_offset[axisIndex(step.axis)] += magnitude;
      rig.sim().ft()->setLoadOffset(ft_offset);
      if (length > 0) {
        later.push_back({step.at_s + length, [&, a = axisIndex(step.axis), magnitude] {
                           ft_offset[a] -= magnitude;
                           rig.sim().ft()->setLoadOffset(ft_offset);
                         }});
      }
    } else if (f == "ft_drift") {
      const int a = axisIndex(step.axis);
      const double rate = step.value != 0 ? step.value : 1.0;  // N/s
      per_cycle = [&, a, rate] {
        ft_offset[a] += rate * period_s;
        rig.sim().ft()->setLoadOffset(ft_offset);
      };
      until([&] { per_cycle = nullptr; });
    } else if (f == "ft_stale") {
      rig.sim().ft()->setFrozenCounter(true);
      until([&rig] { rig.sim().ft()->setFrozenCounter(false); });
    } else if (f == "ft_silent") {
      rig.sim().ft()->setSilent(true);
      until([&rig] { rig.sim().ft()->setSilent(false); });
    } else if (f == "mesh_publish") {
      const std::string& kind = step.detail;
      if (kind == "wrong_size" || kind == "torn") {
        if (auto error = rig.meshWriter().publish(dome)) r.notes.push_back("publish: " + *error);
        corruptPublishedSlot(rig.meshWriter(), kind);
        if (kind == "torn" && end_s > 0) {
          later.push_back(
              {end_s, [&rig] { corruptPublishedSlot(rig.meshWriter(), "torn", false); }});
        }
      } else if (kind == "writer_restart") {
        rig.restartMeshWriter();
        if (auto error = rig.meshWriter().publish(dome)) r.notes.push_back("publish: " + *error);
      } else {
        if (auto error = rig.meshWriter().publish(
                faultyMesh(dome, kind, step.value != 0 ? step.value : 0.008))) {
          r.notes.push_back("publish refused by the writer: " + *error);
        }
      }
    } else if (f == "overrun") {
      overrun_cycles_left = step.count;
    } else if (f == "clock_stall") {
      rig.setClockStalled(true);
      until([&rig] { rig.setClockStalled(false); });
    } else if (f == "clock_jump") {
      rig.jumpControlClock(step.value != 0 ? step.value : 0.05);
    } else if (f == "supervisor_silent") {
      rig.setClientAlive(false);
      until([&rig] { rig.setClientAlive(true); });
    } else if (f == "restart_control") {
      rig.restartControl();
      rig.startup();
    }
  };

  const std::int64_t total_cycles =
      static_cast<std::int64_t>(s.duration_s * board.control.rate_hz + 0.5);
  const std::int64_t start_cycle = rig.cycles();
  {
    const Eigen::Vector3d tcp = rig.sim().plant().state().probe_tcp.translation();
    r.figure("tcp_start_x", tcp.x(), "m");
    r.figure("tcp_start_y", tcp.y(), "m");
    r.figure("tcp_start_z", tcp.z(), "m");
  }
  Eigen::Vector3d tcp_at_detection = Eigen::Vector3d::Zero();
  bool have_detection_tcp = false;
  double max_drift_m = 0.0;
  std::int64_t detect_cycle = -1;
  // The first event after `cycle` (latching: only those whose reaction latches a state).
  auto firstEventAfter = [&](std::int64_t cycle, bool latching) -> const safety::Event* {
    const safety::EventLog& log = rig.core().safetyData().log;
    for (std::size_t i = 0; i < log.size(); ++i) {
      if (log[i].watch == safety::Watch::kReset || log[i].cycle < cycle) continue;
      if (latching && log[i].reaction < safety::Reaction::kRetreat) continue;
      return &log[i];
    }
    return nullptr;
  };
  std::int64_t latch_cycle = -1;
  // Events of earlier control instances (restart_control) are kept here.
  std::vector<safety::Event> events;
  std::size_t events_dropped = 0;
  const safety::EventLog* log_seen = &rig.core().safetyData().log;
  auto harvest = [&] {
    const safety::EventLog& log = *log_seen;
    for (std::size_t i = 0; i < log.size(); ++i) events.push_back(log[i]);
    events_dropped += log.dropped();
  };

  while (rig.cycles() - start_cycle < total_cycles) {
    const double t = rig.timeS() - t_zero;
    for (auto it = later.begin(); it != later.end();) {
      if (it->at_s <= t) {
        it->action();
        it = later.erase(it);
      } else {
        ++it;
      }
    }
    while (next_step < s.timeline.size() && s.timeline[next_step].at_s <= t) {
      if (s.timeline[next_step].fault == "restart_control") harvest();
      applyStep(next_step++);
      log_seen = &rig.core().safetyData().log;
    }
    if (per_cycle) per_cycle();
    rig.setOverrun(overrun_cycles_left > 0);
    if (overrun_cycles_left > 0) --overrun_cycles_left;
    rig.cycle();
    if (waiting) {
      runtime::CommandResult result;
      if (rig.takeDeferred(result)) {
        reply(waiting->step, runtime::describeCommandResult(result), waiting->before);
        waiting.reset();
      }
    }
    if (rig.hasMeshPath() && rig.cycles() % 20 == 0) {
      rig.meshIngest().step();
      mesh_swaps_seen = rig.meshIngest().swapped();
    }
    const sim::PlantState& plant = rig.sim().plant().state();
    peak_true_force = std::max(peak_true_force, plant.contact.force.norm());
    peak_monitor_force = std::max(peak_monitor_force, std::abs(rig.output().normal_force_n));
    for (int j = 0; j < 7; ++j) {
      peak_torque_ratio = std::max(
          peak_torque_ratio, std::abs(rig.output().tau[j]) / board.limits.joints.torque_max[j]);
    }
    const std::int64_t since = fault_cycle >= 0 ? fault_cycle : 0;
    if (detect_cycle < 0) {
      if (const safety::Event* e = firstEventAfter(since, false)) detect_cycle = e->cycle;
    }
    if (latch_cycle < 0) {
      if (const safety::Event* e = firstEventAfter(since, true)) latch_cycle = e->cycle;
    }
    // The reaction and the safe state are timed from the latching event's detection.
    if (latch_cycle >= 0) {
      if (!have_detection_tcp) {
        tcp_at_detection = plant.probe_tcp.translation();
        have_detection_tcp = true;
      }
      max_drift_m =
          std::max(max_drift_m, (plant.probe_tcp.translation() - tcp_at_detection).norm());
      const safety::SafetyState state = rig.core().safetyData().state;
      if (first_abnormal_cycle < 0 && state != safety::SafetyState::kNormal)
        first_abnormal_cycle = rig.cycles() - 1;
      if (first_safe_cycle < 0 &&
          (!rig.output().torque_enabled || rig.sim().plant().brakesEngaged() ||
           state == safety::SafetyState::kRetreat)) {
        first_safe_cycle = rig.cycles() - 1;
      }
    }
    // Memory: the high-water mark after the warm-up against the one during it (the warm-up
    // includes a mesh swap, whose build briefly holds two surfaces).
    if (s.expect.rss_growth_max_kb && rig.cycles() % 1000 == 0) {
      const double rss = residentKb();
      if (t < warmup_s) {
        rss_warm_kb = std::max(rss_warm_kb, rss);
      } else {
        rss_peak_kb = std::max(rss_peak_kb, rss);
      }
    }
  }
  if (waiting) {
    r.expect(false, "no reply to '" + s.timeline[waiting->step].command + "' by the end");
  }
  harvest();
  const sim::PlantState& plant = rig.sim().plant().state();
  const double contact_limit = board.limits.force.contact_limit_n;
  const bool in_tissue = plant.contact.samples_in_contact > 0;
  const bool braked =
      rig.sim().plant().brakesEngaged() && plant.qdot_true.cwiseAbs().maxCoeff() < 0.01;
  r.simulated_s = rig.timeS() - t_zero;

  // Figures.
  r.figure("peak_force_n", peak_true_force, "N");
  r.figure("force_limit_n", contact_limit, "N");
  r.figure("peak_monitor_force_n", peak_monitor_force, "N");
  r.figure("peak_torque_ratio", peak_torque_ratio);
  if (fault_cycle >= 0)
    r.figure("fault_cycle", static_cast<double>(fault_cycle - start_cycle), "cycles");
  if (detect_cycle >= 0) {
    // From the first fault, or (a limit driven past by commands) the last command before it.
    std::int64_t from = fault_cycle;
    if (from < 0) {
      for (const std::int64_t c : command_cycles) {
        if (c <= detect_cycle) from = c;
      }
    }
    r.figure("detect_cycles", static_cast<double>(detect_cycle - std::max<std::int64_t>(from, 0)),
             "cycles");
  }
  if (latch_cycle >= 0) {
    r.figure("latch_cycle", static_cast<double>(latch_cycle - start_cycle), "cycles");
    if (first_abnormal_cycle >= 0)
      r.figure("reaction_cycles", static_cast<double>(first_abnormal_cycle - latch_cycle),
               "cycles");
    if (first_safe_cycle >= 0)
      r.figure("safe_cycles", static_cast<double>(first_safe_cycle - latch_cycle), "cycles");
    r.figure("drift_mm", max_drift_m * 1e3, "mm");
  }
  r.figure("end_in_tissue", in_tissue ? 1 : 0);
  r.figure("end_braked", braked ? 1 : 0);
  r.figure("end_torque_on", rig.output().torque_enabled ? 1 : 0);
  r.figure("hold_error_rad", rig.holdError(), "rad");
  r.figure("events_dropped", static_cast<double>(events_dropped));
  if (rig.hasMeshPath()) {
    r.figure("mesh_swapped", static_cast<double>(rig.meshIngest().swapped()));
    r.figure("mesh_rejected", static_cast<double>(rig.meshIngest().rejected()));
    if (!rig.meshIngest().lastError().empty())
      r.notes.push_back("mesh: " + rig.meshIngest().lastError());
  }
  // Frame loss as the system counts it: SYNCs the master sent that a drive never saw, and F/T
  // samples the sensor's counter says were missed.
  {
    double syncs_sent = 0.0, syncs_seen = 0.0;
    for (int m = 0; m < rig.io().masterCount(); ++m) {
      syncs_sent += static_cast<double>(rig.io().master(m).statistics().syncs_sent) *
                    static_cast<double>(rig.io().master(m).driveCount());
    }
    for (int d = 0; d < rig.sim().driveCount(); ++d)
      syncs_seen += static_cast<double>(rig.sim().drive(d).syncsSeen());
    const double ft_gaps = rig.io().ftDriver()
                               ? static_cast<double>(rig.io().ftDriver()->statistics().counter_gaps)
                               : 0.0;
    r.figure("can_lost_counted", std::max(0.0, syncs_sent - syncs_seen) + ft_gaps, "frames");
  }
  if (s.expect.rss_growth_max_kb) {
    r.figure("rss_warmup_kb", rss_warm_kb, "kB");
    r.figure("rss_end_kb", residentKb(), "kB");
    r.figure("rss_growth_kb",
             rss_warm_kb >= 0 && rss_peak_kb > 0 ? std::max(0.0, rss_peak_kb - rss_warm_kb) : -1,
             "kB");
  }
  r.figure("cycles", static_cast<double>(rig.cycles() - start_cycle), "cycles");
  for (const safety::Event& e : events) {
    if (e.watch == safety::Watch::kReset) continue;
    char text[200];
    std::snprintf(text, sizeof text, "%s %s value=%.4g limit=%.4g index=%d cycle=%lld",
                  safety::toString(e.watch), safety::toString(e.reaction), e.value, e.limit,
                  e.index, static_cast<long long>(e.cycle - start_cycle));
    r.events.push_back(text);
  }

  // Judgement.
  const Expectations& x = s.expect;
  r.expect(peak_true_force <= x.peak_force_factor * contact_limit,
           "peak contact force " + format("%.3f", peak_true_force) + " N above " +
               format("%.3g", x.peak_force_factor) + " x the limit " +
               format("%.3g", contact_limit) + " N");
  // The torque sent never exceeds a joint's torque_max (the controller saturates, the monitor
  // clamps): checked in every scenario.
  r.expect(peak_torque_ratio <= 1.0 + 1e-9, "a commanded torque reached " +
                                                format("%.3f", peak_torque_ratio) +
                                                " x its joint's torque_max");
  const Figure* detect = r.find("detect_cycles");
  if (x.detect_within_cycles) {
    r.expect(detect != nullptr, "nothing was detected");
    if (detect)
      r.expect(detect->value <= *x.detect_within_cycles,
               "detected after " + format("%.0f", detect->value) + " cycles, expected within " +
                   std::to_string(*x.detect_within_cycles));
  }
  const bool expect_reaction = x.reaction_within_cycles.has_value() ||
                               (x.final_safety && *x.final_safety != "normal" && detect != nullptr);
  if (expect_reaction) {
    const int bound = x.reaction_within_cycles.value_or(2);
    const Figure* reaction = r.find("reaction_cycles");
    r.expect(reaction != nullptr, "the safety state never left normal after a latching event");
    if (reaction)
      r.expect(reaction->value <= bound, "reaction " + format("%.0f", reaction->value) +
                                             " cycles after detection, expected within " +
                                             std::to_string(bound));
  }
  if (x.safe_within_cycles) {
    const Figure* safe = r.find("safe_cycles");
    r.expect(safe != nullptr, "no safe state (torque off, brakes, retreat) after the detection");
    if (safe)
      r.expect(safe->value <= *x.safe_within_cycles,
               "safe state " + format("%.0f", safe->value) +
                   " cycles after detection, expected within " +
                   std::to_string(*x.safe_within_cycles));
  }
  if (x.events) {
    // The exact set: each logged kind is expected, each expected one is logged (and matches).
    for (const EventExpectation& e : *x.events) {
      bool found = false;
      for (const safety::Event& event : events) found = found || eventMatches(e, event);
      r.expect(found, "no '" + e.kind + "' event" +
                          (e.limit ? " with limit " + format("%.4g", *e.limit) : std::string()) +
                          (e.value_min ? " with value >= " + format("%.4g", *e.value_min)
                                       : std::string()) +
                          " was logged");
    }
    for (const safety::Event& event : events) {
      if (event.watch == safety::Watch::kReset) continue;
      bool expected = false;
      for (const EventExpectation& e : *x.events)
        expected = expected || e.kind == safety::toString(event.watch);
      r.expect(expected, std::string("unexpected event '") + safety::toString(event.watch) +
                             "' value " + format("%.4g", event.value) + " limit " +
                             format("%.4g", event.limit));
    }
  }
  if (x.final_safety) {
    const std::string state = safety::toString(rig.core().safetyData().state);
    r.expect(state == *x.final_safety,
             "final safety state " + state + ", expected " + *x.final_safety);
  }
  if (x.probe_end) {
    const bool ok = *x.probe_end == "out_of_tissue" ? !in_tissue
                    : *x.probe_end == "braked"      ? braked
                                                    : (!in_tissue || braked);
    r.expect(ok, "probe at the end: " + std::string(in_tissue ? "in tissue" : "out of tissue") +
                     (braked ? ", braked and still" : ", not braked and still") + "; expected " +
                     *x.probe_end);
  }
  if (x.drift_max_mm) {
    const Figure* drift = r.find("drift_mm");
    if (drift)
      r.expect(drift->value <= *x.drift_max_mm, "probe drift " + format("%.2f", drift->value) +
                                                    " mm during the stop, above " +
                                                    format("%.2f", *x.drift_max_mm) + " mm");
  }
  if (x.min_contact_force_n) {
    r.expect(peak_true_force >= *x.min_contact_force_n,
             "peak contact force " + format("%.3f", peak_true_force) +
                 " N: never in contact (>= " + format("%.3f", *x.min_contact_force_n) + " N)");
  }
  if (x.hold_error_max_rad) {
    r.expect(rig.holdError() <= *x.hold_error_max_rad,
             "hold error " + format("%.2e", rig.holdError()) + " rad above " +
                 format("%.2e", *x.hold_error_max_rad));
  }
  if (x.mesh_swapped || x.mesh_rejected || !x.mesh_error_contains.empty()) {
    if (!rig.hasMeshPath()) {
      r.expect(false, "mesh expectations without a mesh_publish step");
    } else {
      if (x.mesh_swapped)
        r.expect(static_cast<int>(rig.meshIngest().swapped()) == *x.mesh_swapped,
                 "meshes swapped in: " + std::to_string(rig.meshIngest().swapped()) +
                     ", expected " + std::to_string(*x.mesh_swapped));
      if (x.mesh_rejected)
        r.expect(static_cast<int>(rig.meshIngest().rejected()) == *x.mesh_rejected,
                 "meshes rejected: " + std::to_string(rig.meshIngest().rejected()) + ", expected " +
                     std::to_string(*x.mesh_rejected));
      for (const std::string& part : x.mesh_error_contains) {
        r.expect(contains(rig.meshIngest().lastError(), part),
                 "the mesh rejection '" + rig.meshIngest().lastError() + "' does not name '" +
                     part + "'");
      }
    }
  }
  if (x.can_lost_min) {
    const double lost = r.find("can_lost_counted")->value;
    r.expect(lost >= static_cast<double>(*x.can_lost_min),
             "frame loss counted " + format("%.0f", lost) + ", expected at least " +
                 std::to_string(*x.can_lost_min));
  }
  if (x.rss_growth_max_kb) {
    const double growth = r.find("rss_growth_kb")->value;
    r.expect(growth >= 0 && growth <= *x.rss_growth_max_kb,
             "RSS growth after warm-up " + format("%.0f", growth) + " kB, expected under " +
                 format("%.0f", *x.rss_growth_max_kb) + " kB");
  }
  r.expect(events_dropped == 0 || x.events.has_value() == false,
           std::to_string(events_dropped) + " safety events dropped from the log");
  r.wall_s = wallNowS() - wall_start;
  r.figure("wall_s", r.wall_s, "s");
  r.passed = r.failures.empty();
  (void)mesh_swaps_seen;
  return r;
}

}  // namespace ius::harness
