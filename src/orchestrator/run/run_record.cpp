#include "orchestrator/run/run_record.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>

#include "orchestrator/orchestrator_error.hpp"

namespace ius::orchestrator {

const char* toString(PhaseStatus status) {
  switch (status) {
    case PhaseStatus::kOk:
      return "ok";
    case PhaseStatus::kFailed:
      return "failed";
    case PhaseStatus::kSkipped:
      return "skipped";
  }
  return "?";
}

bool FigureRecord::ok() const {
  if (relation.empty()) return true;  // reported only
  if (!std::isfinite(value)) return false;
  return relation == "<=" ? value <= bound : value >= bound;
}

std::string FigureRecord::boundText() const {
  if (relation.empty()) return "";
  char text[64];
  std::snprintf(text, sizeof(text), "%s %.4g", relation.c_str(), bound);
  return text;
}

bool RunRecord::allFiguresOk() const {
  for (const FigureRecord& figure : figures)
    if (!figure.ok()) return false;
  return true;
}

const PhaseRecord* RunRecord::phase(const std::string& name) const {
  for (const PhaseRecord& p : phases)
    if (p.name == name) return &p;
  return nullptr;
}

void RunRecord::setFigure(const FigureRecord& figure) {
  for (FigureRecord& f : figures) {
    if (f.name == figure.name) {
      f = figure;
      return;
    }
  }
  figures.push_back(figure);
}

namespace {

// JSON has no NaN: a figure that could not be measured is null.
nlohmann::json number(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

double numberOr(const nlohmann::json& j, const char* key, double fallback) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : fallback;
}

}  // namespace

void writeRunJson(const std::filesystem::path& path, const RunRecord& record) {
  nlohmann::json j;
  j["board_dir"] = record.board_dir;
  j["board_name"] = record.board_name;
  j["command_line"] = record.command_line;
  j["seed"] = record.seed;
  j["started_utc"] = record.started_utc;
  j["phases"] = nlohmann::json::array();
  for (const PhaseRecord& p : record.phases) {
    j["phases"].push_back({{"name", p.name},
                           {"status", toString(p.status)},
                           {"sim_start_s", number(p.sim_start_s)},
                           {"sim_end_s", number(p.sim_end_s)},
                           {"wall_s", number(p.wall_s)},
                           {"message", p.message}});
  }
  j["figures"] = nlohmann::json::array();
  for (const FigureRecord& f : record.figures) {
    j["figures"].push_back({{"name", f.name},
                            {"value", number(f.value)},
                            {"unit", f.unit},
                            {"bound", f.boundText()},
                            {"ok", f.ok()}});
  }
  j["region"] = nlohmann::json::array();
  for (const Eigen::Vector2d& v : record.region) j["region"].push_back({v.x(), v.y()});
  const std::filesystem::path temporary = path.string() + ".tmp";
  {
    std::ofstream out(temporary);
    out << j.dump(2) << "\n";
    if (!out) throw OrchestratorError("cannot write " + temporary.string());
  }
  std::filesystem::rename(temporary, path);
}

RunRecord readRunJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw OrchestratorError("cannot read " + path.string());
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw OrchestratorError(path.string() + ": not JSON: " + e.what());
  }
  RunRecord record;
  try {
    record.board_dir = j.at("board_dir").get<std::string>();
    record.board_name = j.value("board_name", std::string());
    record.command_line = j.value("command_line", std::string());
    record.started_utc = j.value("started_utc", std::string());
    record.seed = j.value("seed", std::uint64_t{1});
    for (const auto& p : j.value("phases", nlohmann::json::array())) {
      PhaseRecord phase;
      phase.name = p.at("name").get<std::string>();
      const std::string status = p.value("status", std::string("ok"));
      phase.status = status == "failed"    ? PhaseStatus::kFailed
                     : status == "skipped" ? PhaseStatus::kSkipped
                                           : PhaseStatus::kOk;
      phase.sim_start_s = numberOr(p, "sim_start_s", NAN);
      phase.sim_end_s = numberOr(p, "sim_end_s", NAN);
      phase.wall_s = numberOr(p, "wall_s", NAN);
      phase.message = p.value("message", std::string());
      record.phases.push_back(phase);
    }
    for (const auto& f : j.value("figures", nlohmann::json::array())) {
      FigureRecord figure;
      figure.name = f.at("name").get<std::string>();
      figure.value = numberOr(f, "value", NAN);
      figure.unit = f.value("unit", std::string());
      // The bound as written: "<= 0.5", ">= 90" or "" (reported only).
      const std::string bound = f.value("bound", std::string());
      if (bound.size() > 3 && (bound.rfind("<=", 0) == 0 || bound.rfind(">=", 0) == 0)) {
        figure.relation = bound.substr(0, 2);
        figure.bound = std::strtod(bound.c_str() + 2, nullptr);
      }
      record.figures.push_back(figure);
    }
    for (const auto& v : j.value("region", nlohmann::json::array()))
      record.region.emplace_back(v.at(0).get<double>(), v.at(1).get<double>());
  } catch (const nlohmann::json::exception& e) {
    throw OrchestratorError(path.string() + ": " + e.what());
  }
  return record;
}

}  // namespace ius::orchestrator
