#include "harness/report.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

namespace ius::harness {

namespace {

std::string number(double value) {
  if (!std::isfinite(value)) return "null";
  char text[48];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

std::string jsonString(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char esc[8];
          std::snprintf(esc, sizeof esc, "\\u%04x", c);
          out += esc;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string jsonList(const std::vector<std::string>& items) {
  std::string out = "[";
  for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + jsonString(items[i]);
  return out + "]";
}

std::string cell(std::string text) {
  for (char& c : text) {
    if (c == '|') c = '/';
    if (c == '\n') c = ' ';
  }
  return text;
}

// The figures a reader looks for first, in this order; the rest follow in the details.
const char* const kKeyFigures[] = {"peak_force_n", "detect_cycles", "reaction_cycles",
                                   "safe_cycles",  "drift_mm",      "wall_s"};

}  // namespace

ScenarioResult resultFor(const Scenario& scenario) {
  ScenarioResult r;
  r.name = scenario.name;
  r.file = scenario.file;
  r.description = scenario.description;
  r.mode = scenario.mode;
  r.tags = scenario.tags;
  r.limits = scenario.limits;
  r.issue10_items = scenario.issue10_items;
  return r;
}

std::string reportMarkdown(const std::vector<ScenarioResult>& results) {
  std::map<std::string, std::pair<int, int>> per_mode;  // passed, failed
  for (const ScenarioResult& r : results) {
    auto& counts = per_mode[toString(r.mode)];
    (r.passed ? counts.first : counts.second) += 1;
  }
  std::string md = "# Safety-limit harness report\n\n| mode | passed | failed |\n|---|---|---|\n";
  int passed = 0, failed = 0;
  for (const auto& [mode, counts] : per_mode) {
    md += "| " + mode + " | " + std::to_string(counts.first) + " | " +
          std::to_string(counts.second) + " |\n";
    passed += counts.first;
    failed += counts.second;
  }
  md += "| all | " + std::to_string(passed) + " | " + std::to_string(failed) + " |\n\n";
  md +=
      "| scenario | mode | limits | issue 10 | peak N (limit) | detect | react | safe | drift mm | "
      "events | wall s | verdict |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ScenarioResult& r : results) {
    auto fig = [&r](const char* name) {
      const Figure* f = r.find(name);
      return f ? number(f->value) : std::string("-");
    };
    std::string kinds;
    for (const std::string& e : r.events) {
      const std::string kind = e.substr(0, e.find(' '));
      if (kinds.find(kind) == std::string::npos) kinds += (kinds.empty() ? "" : ", ") + kind;
    }
    std::string limits, items;
    for (const auto& l : r.limits) limits += (limits.empty() ? "" : ", ") + l;
    for (const auto& i : r.issue10_items) items += (items.empty() ? "" : ", ") + i;
    md += "| " + r.name + " | " + toString(r.mode) + " | " + cell(limits) + " | " + cell(items) +
          " | " + fig("peak_force_n") + " (" + fig("force_limit_n") + ") | " +
          fig("detect_cycles") + " | " + fig("reaction_cycles") + " | " + fig("safe_cycles") +
          " | " + fig("drift_mm") + " | " + cell(kinds.empty() ? "none" : kinds) + " | " +
          fig("wall_s") + " | " + (r.passed ? "pass" : "**FAIL**") + " |\n";
  }
  md += "\n## Details\n";
  for (const ScenarioResult& r : results) {
    md +=
        "\n### " + r.name + " (" + toString(r.mode) + "): " + (r.passed ? "pass" : "FAIL") + "\n\n";
    md += cell(r.description) + "\n\n";
    for (const std::string& f : r.failures) md += "- FAILED: " + cell(f) + "\n";
    std::string figures;
    for (const Figure& f : r.figures) {
      figures += (figures.empty() ? "" : ", ") + f.name + " " + number(f.value) +
                 (f.unit.empty() ? "" : " " + f.unit);
    }
    md += "- figures: " + figures + "\n";
    for (const std::string& e : r.events) md += "- event: " + cell(e) + "\n";
    for (const std::string& reply : r.replies) md += "- reply: `" + cell(reply) + "`\n";
    for (const std::string& n : r.notes) md += "- note: " + cell(n) + "\n";
  }
  (void)kKeyFigures;
  return md;
}

std::string reportJson(const std::vector<ScenarioResult>& results) {
  int passed = 0;
  for (const ScenarioResult& r : results) passed += r.passed;
  std::string json = "{\n  \"passed\": " + std::to_string(passed) + ",\n  \"failed\": " +
                     std::to_string(static_cast<int>(results.size()) - passed) +
                     ",\n  \"scenarios\": [\n";
  for (std::size_t i = 0; i < results.size(); ++i) {
    const ScenarioResult& r = results[i];
    json += "    {\"name\": " + jsonString(r.name) + ", \"mode\": " + jsonString(toString(r.mode)) +
            ", \"verdict\": " + jsonString(r.passed ? "pass" : "fail") +
            ", \"file\": " + jsonString(r.file) + ",\n     \"limits\": " + jsonList(r.limits) +
            ", \"issue10\": " + jsonList(r.issue10_items) + ", \"tags\": " + jsonList(r.tags) +
            ",\n     \"figures\": {";
    for (std::size_t k = 0; k < r.figures.size(); ++k) {
      json += (k ? ", " : "") + jsonString(r.figures[k].name) + ": " + number(r.figures[k].value);
    }
    json += "},\n     \"events\": " + jsonList(r.events) +
            ",\n     \"replies\": " + jsonList(r.replies) +
            ",\n     \"failures\": " + jsonList(r.failures) + ", \"notes\": " + jsonList(r.notes) +
            "}";
    json += i + 1 < results.size() ? ",\n" : "\n";
  }
  return json + "  ]\n}\n";
}

void writeReports(const std::vector<ScenarioResult>& results, const std::string& dir) {
  std::filesystem::create_directories(dir);
  std::ofstream md(std::filesystem::path(dir) / "report.md");
  std::ofstream json(std::filesystem::path(dir) / "report.json");
  if (!md || !json) throw std::runtime_error("harness: cannot write the report in " + dir);
  md << reportMarkdown(results);
  json << reportJson(results);
}

}  // namespace ius::harness
