#include "harness/scenario_loader.hpp"

#include <algorithm>
#include <cmath>

#include <yaml-cpp/yaml.h>

#include "board/board_error.hpp"
#include "board/yaml_field.hpp"
#include "control/safety/safety_types.hpp"

namespace ius::harness {

namespace {

using board::YamlField;

bool contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

std::string joined(const std::vector<std::string>& list) {
  std::string text;
  for (const std::string& item : list) text += (text.empty() ? "" : ", ") + item;
  return text;
}

std::vector<std::string> texts(const YamlField& field) {
  std::vector<std::string> out;
  for (const YamlField& item : field.sequence()) out.push_back(item.text());
  return out;
}

// A scalar or a flow list / map as YAML text (for board edits).
std::string yamlText(const YAML::Node& node) {
  YAML::Emitter emitter;
  emitter << YAML::Flow << node;
  return emitter.c_str();
}

const std::vector<std::string> kSafetyStates{"normal", "retreat", "stop1", "stop0"};
const std::vector<std::string> kProbeEnds{"out_of_tissue", "braked", "out_of_tissue_or_braked"};
// Every watch the monitor has, by its logged name (the monitor's own list: one source).
const std::vector<std::string> kWatches = [] {
  std::vector<std::string> names;
  for (std::size_t i = 0; i < ius::safety::kWatchCount; ++i) {
    names.push_back(ius::safety::toString(static_cast<ius::safety::Watch>(i)));
  }
  return names;
}();
// Faults that act on one joint's drive.
const std::vector<std::string> kJointFaults{"drive_silent", "drive_fault", "encoder_jump",
                                            "encoder_stuck", "encoder_stale"};
const std::vector<std::string> kMeshKinds{
    "dome",   "nan",  "bad_index",   "wrong_size", "torn",      "flipped",        "wall",  "tiny",
    "closed", "soup", "wrong_units", "pieces",     "moved_far", "writer_restart", "raised"};

void readStep(const YamlField& f, Mode mode, Step& step) {
  f.allowKeys({"at", "command", "fault", "joint", "value", "for", "axis", "detail", "count",
               "reply", "reply_contains", "state_unchanged"});
  step.at_s = f.at("at").nonNegative();
  const auto command = f.find("command");
  const auto fault = f.find("fault");
  if (command.has_value() == fault.has_value()) {
    f.fail("exactly one of 'command' and 'fault'");
  }
  if (command) {
    step.command = command->text();
    if (step.command.empty()) command->fail("an operator command line");
  } else {
    const std::vector<std::string>& known =
        mode == Mode::kLockstep ? lockstepFaults() : processFaults();
    step.fault = fault->text();
    if (!contains(known, step.fault)) {
      fault->fail(std::string("one of the ") + toString(mode) + " faults: " + joined(known));
    }
  }
  if (auto joint = f.find("joint")) step.joint = static_cast<int>(joint->integerIn(1, 7)) - 1;
  if (contains(kJointFaults, step.fault) && step.joint < 0) {
    f.fail("a 'joint' (1..7) for the fault " + step.fault);
  }
  if (auto value = f.find("value")) step.value = value->number();
  if (auto length = f.find("for")) step.duration_s = length->positive();
  if (auto axis = f.find("axis")) step.axis = axis->oneOf({"fx", "fy", "fz", "tx", "ty", "tz"});
  if (auto detail = f.find("detail")) step.detail = detail->text();
  if (step.fault == "mesh_publish" && !contains(kMeshKinds, step.detail)) {
    (f.find("detail") ? *f.find("detail") : f)
        .fail("a mesh 'detail': one of " + joined(kMeshKinds));
  }
  if (auto count = f.find("count")) step.count = static_cast<int>(count->integerIn(1, 100000));
  if (auto reply = f.find("reply")) {
    step.reply_prefix = reply->text();
    if (step.command.empty() && step.fault.rfind("socket_", 0) != 0) {
      reply->fail("no 'reply' on a fault step that sends no command");
    }
  }
  if (auto parts = f.find("reply_contains")) step.reply_contains = texts(*parts);
  if (auto unchanged = f.find("state_unchanged")) step.state_unchanged = unchanged->boolean();
}

void readEvents(const YamlField& f, std::vector<EventExpectation>& out) {
  for (const YamlField& item : f.sequence()) {
    EventExpectation e;
    if (item.isMap()) {
      item.allowKeys({"kind", "limit", "value_min", "value_max"});
      e.kind = item.at("kind").text();
      if (auto limit = item.find("limit")) e.limit = limit->number();
      if (auto low = item.find("value_min")) e.value_min = low->number();
      if (auto high = item.find("value_max")) e.value_max = high->number();
      if (!contains(kWatches, e.kind)) item.at("kind").fail("a safety event: " + joined(kWatches));
    } else {
      e.kind = item.text();
      if (!contains(kWatches, e.kind)) item.fail("a safety event: " + joined(kWatches));
    }
    out.push_back(e);
  }
}

void readExpect(const YamlField& f, Expectations& e) {
  f.allowKeys({"peak_force_factor",
               "detect_within_cycles",
               "reaction_within_cycles",
               "safe_within_cycles",
               "events",
               "final_safety",
               "probe_end",
               "drift_max_mm",
               "min_contact_force_n",
               "hold_error_max_rad",
               "mesh_swapped",
               "mesh_rejected",
               "mesh_error_contains",
               "board_error_contains",
               "can_lost_min",
               "rss_growth_max_kb",
               "warmup_s",
               "status_contains",
               "control_stdout_contains",
               "control_stderr_contains",
               "control_stdout_absent",
               "control_exit",
               "sim_brakes",
               "control_exit_within_s"});
  if (auto v = f.find("peak_force_factor")) e.peak_force_factor = v->positive();
  if (auto v = f.find("detect_within_cycles"))
    e.detect_within_cycles = static_cast<int>(v->integerIn(0, 10000000));
  if (auto v = f.find("reaction_within_cycles"))
    e.reaction_within_cycles = static_cast<int>(v->integerIn(0, 10000000));
  if (auto v = f.find("safe_within_cycles"))
    e.safe_within_cycles = static_cast<int>(v->integerIn(0, 10000000));
  if (auto v = f.find("events")) {
    e.events.emplace();
    readEvents(*v, *e.events);
  }
  if (auto v = f.find("final_safety")) {
    e.final_safety = v->oneOf({"normal", "retreat", "stop1", "stop0"});
  }
  if (auto v = f.find("probe_end")) {
    e.probe_end = v->oneOf({"out_of_tissue", "braked", "out_of_tissue_or_braked"});
  }
  if (auto v = f.find("drift_max_mm")) e.drift_max_mm = v->nonNegative();
  if (auto v = f.find("min_contact_force_n")) e.min_contact_force_n = v->nonNegative();
  if (auto v = f.find("hold_error_max_rad")) e.hold_error_max_rad = v->positive();
  if (auto v = f.find("mesh_swapped")) e.mesh_swapped = static_cast<int>(v->integerIn(0, 1000000));
  if (auto v = f.find("mesh_rejected"))
    e.mesh_rejected = static_cast<int>(v->integerIn(0, 1000000));
  if (auto v = f.find("mesh_error_contains")) e.mesh_error_contains = texts(*v);
  if (auto v = f.find("board_error_contains")) e.board_error_contains = texts(*v);
  if (auto v = f.find("can_lost_min")) e.can_lost_min = v->integerIn(0, 1L << 40);
  if (auto v = f.find("rss_growth_max_kb")) e.rss_growth_max_kb = v->positive();
  if (auto v = f.find("warmup_s")) e.warmup_s = v->nonNegative();
  if (auto v = f.find("status_contains")) e.status_contains = texts(*v);
  if (auto v = f.find("control_stdout_contains")) e.control_stdout_contains = texts(*v);
  if (auto v = f.find("control_stderr_contains")) e.control_stderr_contains = texts(*v);
  if (auto v = f.find("control_stdout_absent")) e.control_stdout_absent = texts(*v);
  if (auto v = f.find("control_exit")) e.control_exit = static_cast<int>(v->integerIn(0, 255));
  if (auto v = f.find("sim_brakes")) e.sim_brakes = v->numberIn(0, 1);
  if (auto v = f.find("control_exit_within_s")) e.control_exit_within_s = v->positive();
}

void readBoard(const YamlField& f, Scenario& s, const YAML::Node& raw) {
  if (!f.isMap()) {
    s.board_dir = f.text();
    return;
  }
  f.allowKeys({"dir", "set", "remove", "replace", "tissue"});
  if (auto dir = f.find("dir")) s.board_dir = dir->text();
  if (auto set = f.find("set")) {
    if (!set->isMap()) set->fail("a mapping of field paths to values");
    for (const auto& item : raw["set"]) {
      BoardEdit edit;
      edit.kind = BoardEdit::Kind::kSet;
      edit.path = item.first.Scalar();
      edit.value = yamlText(item.second);
      s.board_edits.push_back(edit);
    }
  }
  if (auto remove = f.find("remove")) {
    for (const std::string& path : texts(*remove)) {
      BoardEdit edit;
      edit.kind = BoardEdit::Kind::kRemove;
      edit.path = path;
      s.board_edits.push_back(edit);
    }
  }
  if (auto replace = f.find("replace")) {
    for (const YamlField& item : replace->sequence()) {
      item.allowKeys({"from", "to"});
      BoardEdit edit;
      edit.kind = BoardEdit::Kind::kReplaceText;
      edit.from = item.at("from").text();
      edit.value = item.at("to").text();
      if (edit.from.empty()) item.at("from").fail("the text to replace");
      s.board_edits.push_back(edit);
    }
  }
  if (auto tissue = f.find("tissue"))
    s.coarse_tissue = tissue->oneOf({"coarse", "board"}) == std::string("coarse");
}

}  // namespace

const char* toString(Mode mode) {
  return mode == Mode::kLockstep ? "lockstep" : "processes";
}

bool Scenario::hasTag(const std::string& tag) const {
  return contains(tags, tag);
}

const std::vector<std::string>& lockstepFaults() {
  static const std::vector<std::string> faults{
      // CAN (the control side's fault injector; detail: '@' id selector)
      "can_drop", "can_delay", "can_corrupt", "can_duplicate", "can_reorder", "can_busoff",
      "can_silent", "can_babble",
      // drives and encoders (the CiA 402 emulator of `joint`)
      "drive_silent", "drive_fault", "estop", "encoder_jump", "encoder_stuck", "encoder_stale",
      // F/T (the ATI emulator: before digitising)
      "ft_spike", "ft_drift", "ft_saturate", "ft_stale", "ft_silent", "ft_bias_jump",
      // mesh (through the channel, the ingest and the surface swap)
      "mesh_publish",
      // timing
      "overrun", "clock_stall", "clock_jump",
      // the operator and the supervisor
      "supervisor_silent", "restart_control"};
  return faults;
}

const std::vector<std::string>& processFaults() {
  static const std::vector<std::string> faults{
      "sigterm_control",     "sigint_control",  "kill9_control",      "kill9_sim",
      "sigterm_sim",         "restart_control", "stop_keepalive",     "socket_malformed",
      "socket_out_of_range", "socket_flood",    "socket_slow_reader", "socket_idle",
      "mesh_corrupt"};
  return faults;
}

Scenario loadScenario(const std::filesystem::path& file) {
  YAML::Node document;
  try {
    document = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file.string() + ": not YAML: " + e.what());
  }
  Scenario s;
  s.file = file.string();
  s.name = file.stem().string();
  try {
    board::rejectDuplicateKeys(document, s.file, "");
    const YamlField root(document, s.file, "");
    if (!root.isMap()) root.fail("a scenario mapping");
    root.allowKeys({"description", "mode", "tags", "seed", "board", "duration_s", "start_order",
                    "timeline", "expect", "issue10", "limits"});
    s.description = root.at("description").text();
    s.mode = root.at("mode").oneOf({"lockstep", "processes"}) == std::string("lockstep")
                 ? Mode::kLockstep
                 : Mode::kProcesses;
    if (auto tags = root.find("tags")) s.tags = texts(*tags);
    if (auto seed = root.find("seed"))
      s.seed = static_cast<std::uint64_t>(seed->integerIn(0, 1L << 40));
    if (auto b = root.find("board")) readBoard(*b, s, document["board"]);
    s.duration_s = root.at("duration_s").positive();
    if (auto order = root.find("start_order")) s.start_order = order->oneOf({"normal", "reversed"});
    if (auto items = root.find("issue10")) s.issue10_items = texts(*items);
    if (auto limits = root.find("limits")) s.limits = texts(*limits);
    if (auto timeline = root.find("timeline")) {
      int i = 0;
      for (const YamlField& item : timeline->sequence()) {
        Step step;
        readStep(item, s.mode, step);
        if (step.at_s > s.duration_s) {
          item.at("at").fail("a time within duration_s (" + std::to_string(s.duration_s) + ")");
        }
        s.timeline.push_back(step);
        ++i;
      }
    }
    std::stable_sort(s.timeline.begin(), s.timeline.end(),
                     [](const Step& a, const Step& b) { return a.at_s < b.at_s; });
    readExpect(root.at("expect"), s.expect);
  } catch (const board::BoardError& e) {
    throw ScenarioError(e.what());
  }
  return s;
}

std::vector<Scenario> loadScenarios(const std::filesystem::path& dir) {
  std::vector<std::filesystem::path> files;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (entry.path().extension() == ".yaml") files.push_back(entry.path());
  }
  if (error) throw ScenarioError(dir.string() + ": cannot list the scenarios: " + error.message());
  std::sort(files.begin(), files.end());
  std::vector<Scenario> scenarios;
  for (const auto& file : files) scenarios.push_back(loadScenario(file));
  return scenarios;
}

}  // namespace ius::harness
