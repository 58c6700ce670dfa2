#pragma once
// One safety-limit scenario as its YAML file describes it (tests/scenarios/*.yaml; the format is
// in tests/scenarios/README.md): the mode, the board (with optional edits), the duration, a
// timeline of operator commands and injected faults at simulated times, and the expectations
// the run is judged by. Plain data: loadScenario() fills it, the runners read it.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace ius::harness {

enum class Mode { kLockstep, kProcesses };
const char* toString(Mode mode);

// An edit of the scenario's board before it is loaded: a field set to a YAML value, a field
// removed, or a raw text replacement (for what YAML cannot express: duplicate keys, octal).
struct BoardEdit {
  enum class Kind { kSet, kRemove, kReplaceText } kind = Kind::kSet;
  std::string path;   // dotted, list items by index: drives.0.joint
  std::string value;  // kSet: YAML text; kReplaceText: the replacement
  std::string from;   // kReplaceText: the text replaced (must occur)
};

struct Step {
  double at_s = 0.0;
  // Exactly one of command (an operator line, docs/command-protocol.md) or fault.
  std::string command;
  std::string fault;
  // Fault parameters (which apply depends on the fault; the loader checks).
  int joint = -1;            // 0-based drive / joint index (the file counts from 1)
  double value = 0.0;        // magnitude: N, rad, s, counts, probability...
  double duration_s = -1.0;  // how long the fault lasts; < 0: to the end
  std::string axis = "fz";   // F/T component: fx fy fz tx ty tz
  std::string detail;        // CAN: ids ("0x181" or "0x180-0x1ff"); mesh: which mesh
  int count = 1;             // socket clients, repeated lines, overrun cycles
  // Expectations on this step's reply (commands only).
  std::optional<std::string> reply_prefix;  // "ok", "error contact:"
  std::vector<std::string> reply_contains;  // every one must occur in the reply
  bool state_unchanged = false;             // safety state, mode and latches as before
};

struct EventExpectation {
  std::string kind;  // safety::toString(Watch), e.g. contact_force
  std::optional<double> limit;
  std::optional<double> value_min;
  std::optional<double> value_max;
};

struct Expectations {
  double peak_force_factor = 1.1;  // true contact force <= factor * contact_limit_n, always
  std::optional<int> detect_within_cycles;    // first event after the first fault step
  std::optional<int> reaction_within_cycles;  // safety state leaves normal after detection
  std::optional<int> safe_within_cycles;      // torque off, brakes or retreat after detection
  std::optional<std::vector<EventExpectation>> events;  // the exact set (resets not counted)
  std::optional<std::string> final_safety;              // normal retreat stop1 stop0
  std::optional<std::string> probe_end;       // out_of_tissue, braked, out_of_tissue_or_braked
  std::optional<double> drift_max_mm;         // probe travel from detection to the end
  std::optional<double> min_contact_force_n;  // the scan really was in contact (peak)
  std::optional<double> hold_error_max_rad;   // joint hold error at the end
  std::optional<int> mesh_swapped;
  std::optional<int> mesh_rejected;
  std::vector<std::string> mesh_error_contains;
  std::vector<std::string> board_error_contains;  // the board must be refused, naming these
  std::optional<long> can_lost_min;               // frames the injector dropped, counted
  std::optional<double> rss_growth_max_kb;        // after warm-up
  std::optional<double> warmup_s;                 // default 60 s (for rss_growth)
  // Processes mode.
  std::vector<std::string> status_contains;  // the last status line
  std::vector<std::string> control_stdout_contains;
  std::vector<std::string> control_stderr_contains;
  std::vector<std::string> control_stdout_absent;
  std::optional<int> control_exit;
  std::optional<double> sim_brakes;  // ius-sim's closing figure sim_brakes
  std::optional<double> control_exit_within_s;
};

struct Scenario {
  std::string name;  // the file's stem
  std::string file;
  std::string description;
  std::vector<std::string> issue10_items;  // which items of issue 10 it proves ("1", "14")
  std::vector<std::string> limits;         // which board limits it drives past
  Mode mode = Mode::kLockstep;
  std::vector<std::string> tags;  // "smoke" (the ctest subset), "soak" (left out of CI's set)
  std::uint64_t seed = 1;
  std::string board_dir = "boards/sim";  // relative to the source tree
  std::vector<BoardEdit> board_edits;
  bool coarse_tissue = true;  // 10 x 3 probe-face samples (same stiffness per area): faster
  double duration_s = 5.0;
  std::string start_order = "normal";  // processes: "reversed" starts ius-control first
  std::vector<Step> timeline;          // sorted by at_s
  Expectations expect;

  bool hasTag(const std::string& tag) const;
};

}  // namespace ius::harness
