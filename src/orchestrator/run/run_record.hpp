#pragma once
// What a run of `ius run` did, as run.json records it (docs/run-folder.md): the
// board and command line, each phase with its simulated and wall time and its outcome, the
// figures with their bounds and verdicts, the scan region. Written after every phase, so a run
// that fails or is killed half-way still says how far it got and why.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace ius::orchestrator {

enum class PhaseStatus { kOk, kFailed, kSkipped };
const char* toString(PhaseStatus status);

struct PhaseRecord {
  std::string name;
  PhaseStatus status = PhaseStatus::kOk;
  double sim_start_s = 0.0, sim_end_s = 0.0;
  double wall_s = 0.0;
  std::string message;  // the cause of a failure; else what the phase achieved
};

// A figure and its bound: `ok` when `value relation bound` holds (no bound: always ok).
struct FigureRecord {
  std::string name;
  double value = 0.0;
  std::string unit;
  std::string relation;  // "<=", ">=" or "" (reported, not bounded)
  double bound = 0.0;
  bool ok() const;
  std::string boundText() const;  // e.g. "<= 0.5"; "" without a bound
};

struct RunRecord {
  std::string board_dir, board_name, command_line, started_utc;
  std::uint64_t seed = 1;
  std::vector<PhaseRecord> phases;
  std::vector<FigureRecord> figures;
  std::vector<Eigen::Vector2d> region;  // the scan region on the chart (m)

  bool allFiguresOk() const;
  const PhaseRecord* phase(const std::string& name) const;
  // Replaces the figure of that name, or appends it.
  void setFigure(const FigureRecord& figure);
};

// run.json: written whole to a temporary file, then renamed (a reader never sees half a file).
void writeRunJson(const std::filesystem::path& path, const RunRecord& record);
// Reads what writeRunJson wrote (for `ius run --phase` on an existing run folder). Throws
// OrchestratorError naming the file and the field.
RunRecord readRunJson(const std::filesystem::path& path);

}  // namespace ius::orchestrator
