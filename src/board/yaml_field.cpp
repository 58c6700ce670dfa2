#include "board/yaml_field.hpp"

#include <cmath>
#include <sstream>

#include "board/board_error.hpp"

namespace ius::board {

YamlField::YamlField(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

std::string YamlField::valueText() const {
  if (!node_.IsDefined() || node_.IsNull()) return "(missing)";
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  YAML::Emitter emitter;
  emitter << YAML::Flow << node_;
  return emitter.c_str();
}

void YamlField::fail(const std::string& expected) const {
  throw BoardError(file_ + ": " + (path_.empty() ? "(top level)" : path_) + " = " + valueText() +
                   ": expected " + expected);
}

YamlField YamlField::at(const std::string& key) const {
  if (!node_.IsMap()) fail("a mapping with the key '" + key + "'");
  const std::string child_path = path_.empty() ? key : path_ + "." + key;
  YAML::Node child = node_[key];
  if (!child.IsDefined()) {
    throw BoardError(file_ + ": " + child_path + " = (missing): expected a value");
  }
  return YamlField(child, file_, child_path);
}

std::optional<YamlField> YamlField::find(const std::string& key) const {
  if (!node_.IsMap()) fail("a mapping");
  YAML::Node child = node_[key];
  if (!child.IsDefined() || child.IsNull()) return std::nullopt;
  return YamlField(child, file_, path_.empty() ? key : path_ + "." + key);
}

void YamlField::allowKeys(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) fail("a mapping");
  for (const auto& item : node_) {
    const std::string key = item.first.as<std::string>();
    bool known = false;
    for (const char* name : allowed) known = known || key == name;
    if (!known) {
      std::string list;
      for (const char* name : allowed) list += std::string(list.empty() ? "" : ", ") + name;
      throw BoardError(file_ + ": " + (path_.empty() ? key : path_ + "." + key) +
                       ": unknown field; expected one of: " + list);
    }
  }
}

std::vector<YamlField> YamlField::sequence() const {
  if (!node_.IsSequence()) fail("a list");
  std::vector<YamlField> items;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    items.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
  }
  return items;
}

std::string YamlField::text() const {
  if (!node_.IsScalar() || node_.Scalar().empty()) fail("a non-empty string");
  return node_.Scalar();
}

bool YamlField::boolean() const {
  bool value = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) fail("true or false");
  return value;
}

double YamlField::number() const {
  if (!node_.IsScalar()) fail("a number");
  std::istringstream stream(node_.Scalar());
  double value = 0.0;
  stream >> value;
  if (stream.fail() || !stream.eof() || !std::isfinite(value)) fail("a finite number");
  return value;
}

double YamlField::positive() const {
  const double value = number();
  if (!(value > 0.0)) fail("a number > 0");
  return value;
}

double YamlField::nonNegative() const {
  const double value = number();
  if (!(value >= 0.0)) fail("a number >= 0");
  return value;
}

double YamlField::numberIn(double low, double high) const {
  const double value = number();
  if (value < low || value > high) {
    std::ostringstream expected;
    expected << "a number in [" << low << ", " << high << "]";
    fail(expected.str());
  }
  return value;
}

long YamlField::integerIn(long low, long high) const {
  const std::string expected =
      "an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]";
  if (!node_.IsScalar()) fail(expected);
  const std::string& raw = node_.Scalar();
  std::size_t used = 0;
  long value = 0;
  try {
    value = std::stol(raw, &used, 0);  // base 0: accepts 0x hex for CAN ids
  } catch (const std::exception&) {
    fail(expected);
  }
  if (used != raw.size() || value < low || value > high) fail(expected);
  return value;
}

Vector3 YamlField::unitVector() const {
  const Vector3 value = vector<3>();
  if (value.norm() < 1e-9) fail("a non-zero 3-vector");
  return value.normalized();
}

std::string YamlField::oneOf(std::initializer_list<const char*> choices) const {
  const std::string value = node_.IsScalar() ? node_.Scalar() : std::string();
  std::string list;
  for (const char* choice : choices) {
    if (value == choice) return value;
    list += std::string(list.empty() ? "" : ", ") + choice;
  }
  fail("one of: " + list);
}

}  // namespace ius::board
