#include "orchestrator/run/phase_progress.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace ius::orchestrator {

namespace {

constexpr int kBarWidth = 30;

double wallNowS() {
  using namespace std::chrono;
  return duration<double>(steady_clock::now().time_since_epoch()).count();
}

}  // namespace

PhaseProgress::PhaseProgress(std::FILE* out, std::FILE* log, bool terminal)
    : out_(out), log_(log), terminal_(terminal) {}

void PhaseProgress::begin(const std::string& phase) {
  phase_ = phase;
  text_.clear();
  percent_ = 0.0;
  logged_decile_ = -1;
  logged_text_.clear();
  last_draw_s_ = -1.0;
  update(0.0, "starting");
}

void PhaseProgress::update(double percent, const std::string& text) {
  percent_ = std::clamp(percent, 0.0, 100.0);
  text_ = text;
  const int decile = static_cast<int>(percent_ / 10.0);
  const bool new_decile = decile != logged_decile_;
  if (log_ != nullptr && (new_decile || text != logged_text_)) {
    std::fprintf(log_, "progress %s %.0f%% %s\n", phase_.c_str(), percent_, text.c_str());
    std::fflush(log_);
  }
  logged_decile_ = decile;
  logged_text_ = text;
  if (terminal_) {
    const double now = wallNowS();
    if (last_draw_s_ < 0.0 || now - last_draw_s_ >= 0.1) {
      draw(false);
      last_draw_s_ = now;
    }
  } else if (new_decile) {
    draw(false);  // not a terminal (CI, a pipe): one line per 10 %
  }
}

void PhaseProgress::draw(bool final_line) {
  const int filled = static_cast<int>(std::lround(percent_ / 100.0 * kBarWidth));
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(kBarWidth - filled), '-');
  // A running line is cut to its width (it is redrawn in place); a phase's last line is whole.
  if (final_line) {
    std::fprintf(out_, "%s[%-11s] %s %3.0f%%  %s\n", terminal_ ? "\r" : "", phase_.c_str(),
                 bar.c_str(), percent_, text_.c_str());
  } else {
    std::fprintf(out_, "%s[%-11s] %s %3.0f%%  %-40.40s%s", terminal_ ? "\r" : "", phase_.c_str(),
                 bar.c_str(), percent_, text_.c_str(), terminal_ ? "" : "\n");
  }
  std::fflush(out_);
}

void PhaseProgress::end(bool ok, const std::string& text, double sim_s, double wall_s) {
  char line[512];
  std::snprintf(line, sizeof(line), "%s (%.1f s simulated, %.1f s wall)%s%s", ok ? "ok" : "FAILED",
                sim_s, wall_s, text.empty() ? "" : ": ", text.c_str());
  if (ok) percent_ = 100.0;
  text_ = line;
  draw(true);
  if (log_ != nullptr) {
    std::fprintf(log_, "phase %s %s\n", phase_.c_str(), line);
    std::fflush(log_);
  }
}

void PhaseProgress::note(const std::string& text) {
  std::fprintf(out_, "%s\n", text.c_str());
  std::fflush(out_);
  if (log_ != nullptr) {
    std::fprintf(log_, "%s\n", text.c_str());
    std::fflush(log_);
  }
}

}  // namespace ius::orchestrator
