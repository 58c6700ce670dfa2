#include "orchestrator/run/telemetry_table.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "orchestrator/orchestrator_error.hpp"

namespace ius::orchestrator {

namespace {

bool isTextColumn(const std::string& name) {
  return name == "mode" || name == "state" || name == "safety";
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream stream(line);
  std::string field;
  while (std::getline(stream, field, ',')) fields.push_back(field);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

}  // namespace

TelemetryTable TelemetryTable::read(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw OrchestratorError("cannot read telemetry " + path.string());
  TelemetryTable table;
  table.source_ = path.string();
  std::string line;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    header = splitCsv(line);
    break;
  }
  if (header.empty()) throw OrchestratorError(path.string() + ": no header line");
  for (const std::string& name : header) {
    if (isTextColumn(name)) {
      table.texts_[name];
    } else {
      table.numbers_[name];
    }
  }
  std::size_t line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.empty() || line[0] == '#') continue;  // the writer's "# dropped" lines
    const std::vector<std::string> fields = splitCsv(line);
    if (fields.size() != header.size()) {
      throw OrchestratorError(path.string() + " line " + std::to_string(line_number) + ": " +
                              std::to_string(fields.size()) + " fields, the header has " +
                              std::to_string(header.size()));
    }
    for (std::size_t c = 0; c < header.size(); ++c) {
      if (isTextColumn(header[c])) {
        table.texts_[header[c]].push_back(fields[c]);
        continue;
      }
      char* end = nullptr;
      const double value = fields[c].empty() ? NAN : std::strtod(fields[c].c_str(), &end);
      if (!fields[c].empty() && (end == fields[c].c_str() || *end != '\0')) {
        throw OrchestratorError(path.string() + " line " + std::to_string(line_number) +
                                ": column " + header[c] + " = '" + fields[c] + "' is not a number");
      }
      table.numbers_[header[c]].push_back(value);
    }
    ++table.rows_;
  }
  return table;
}

bool TelemetryTable::has(const std::string& column) const {
  return numbers_.count(column) != 0 || texts_.count(column) != 0;
}

const std::vector<double>& TelemetryTable::column(const std::string& name) const {
  const auto it = numbers_.find(name);
  if (it == numbers_.end()) throw OrchestratorError(source_ + ": no numeric column '" + name + "'");
  return it->second;
}

const std::vector<std::string>& TelemetryTable::text(const std::string& name) const {
  const auto it = texts_.find(name);
  if (it == texts_.end()) throw OrchestratorError(source_ + ": no text column '" + name + "'");
  return it->second;
}

}  // namespace ius::orchestrator
