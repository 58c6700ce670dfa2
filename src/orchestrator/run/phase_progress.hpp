#pragma once
// What `ius run` shows while a phase runs: one line per phase with a bar and a percentage,
//   [scan       ] ##############---------------  48%  line 2 of 3
// redrawn in place on a terminal (at most 10 times a second) and, whatever the output, written
// as plain lines to the run's log (run.log): the phase, the percentage and the text, so a log
// read afterwards shows the same progress without control characters.
#include <cstdio>
#include <string>

namespace ius::orchestrator {

class PhaseProgress {
 public:
  // `log` may be nullptr (no log). `terminal`: redraw in place (isatty of the output).
  PhaseProgress(std::FILE* out, std::FILE* log, bool terminal);

  void begin(const std::string& phase);
  // percent in [0, 100]; text: what is being done (short).
  void update(double percent, const std::string& text);
  // The phase's last line: "ok" / "FAILED: <cause>", with its simulated and wall seconds.
  void end(bool ok, const std::string& text, double sim_s, double wall_s);
  // A line outside any phase (e.g. where the report is).
  void note(const std::string& text);

 private:
  void draw(bool final_line);

  std::FILE* out_;
  std::FILE* log_;
  bool terminal_;
  std::string phase_, text_;
  double percent_ = 0.0;
  int logged_decile_ = -1;  // the log gets one line per 10 % (and every text change)
  std::string logged_text_;
  double last_draw_s_ = -1.0;  // wall time of the last redraw
};

}  // namespace ius::orchestrator
