#pragma once
// ius-control's telemetry.csv (docs/run-folder.md) read back by column name, for the figures
// and plots of a run. Numeric columns are doubles (NaN where the file says nan or is empty);
// the text columns (mode, state, safety) are kept as text.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ius::orchestrator {

class TelemetryTable {
 public:
  // Throws OrchestratorError naming the file, the line and the column on a malformed file.
  static TelemetryTable read(const std::filesystem::path& path);

  std::size_t rows() const { return rows_; }
  bool has(const std::string& column) const;
  // Throws OrchestratorError naming the column when the file has none of that name.
  const std::vector<double>& column(const std::string& name) const;
  const std::vector<std::string>& text(const std::string& name) const;

 private:
  std::string source_;
  std::size_t rows_ = 0;
  std::map<std::string, std::vector<double>> numbers_;
  std::map<std::string, std::vector<std::string>> texts_;
};

}  // namespace ius::orchestrator
