#include "orchestrator/figures.hpp"

#include <cstdlib>
#include <sstream>

#include "orchestrator/orchestrator_error.hpp"

namespace ius::orchestrator {

namespace {

double toNumber(const std::string& word, const std::string& name, const std::string& source) {
  char* end = nullptr;
  const double value = std::strtod(word.c_str(), &end);
  if (word.empty() || end != word.c_str() + word.size()) {
    throw OrchestratorError("figure '" + name + "' in " + source + ": '" + word +
                            "' is not a number");
  }
  return value;
}

}  // namespace

Figures Figures::parse(const std::string& text, const std::string& source) {
  Figures figures;
  figures.source_ = source;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    const auto space = line.find(' ');
    if (space == std::string::npos || space == 0) continue;
    const auto value = line.find_first_not_of(' ', space);
    if (value == std::string::npos) continue;
    figures.lines_.emplace(line.substr(0, space), line.substr(value));
  }
  return figures;
}

const std::string& Figures::text(const std::string& name) const {
  const auto it = lines_.find(name);
  if (it == lines_.end()) {
    throw OrchestratorError("figure '" + name + "' missing from " + source_);
  }
  return it->second;
}

double Figures::number(const std::string& name) const {
  std::istringstream words(text(name));
  std::string word;
  words >> word;
  return toNumber(word, name, source_);
}

std::vector<double> Figures::numbers(const std::string& name) const {
  std::istringstream words(text(name));
  std::vector<double> values;
  for (std::string word; words >> word;) values.push_back(toNumber(word, name, source_));
  return values;
}

std::string Figures::unit(const std::string& name) const {
  std::istringstream words(text(name));
  std::string value, unit;
  words >> value >> unit;
  return unit;
}

}  // namespace ius::orchestrator
