#include "board/yaml_field.hpp"

#include <cctype>
#include <cmath>
#include <map>
#include <sstream>

#include "board/board_error.hpp"

namespace ius::board {

namespace {

constexpr const char* kNoLeadingZero =
    "a number without a leading zero (a leading 0 reads as octal; write 0x.. for hex)";

// "010", "-07", "00.5": a zero followed by another digit.
bool hasLeadingZero(const std::string& raw) {
  const std::size_t start = !raw.empty() && (raw[0] == '-' || raw[0] == '+') ? 1 : 0;
  return raw.size() > start + 1 && raw[start] == '0' &&
         std::isdigit(static_cast<unsigned char>(raw[start + 1]));
}

std::string lineOf(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.is_null() ? std::string("?") : std::to_string(mark.line + 1);
}

}  // namespace

void rejectDuplicateKeys(const YAML::Node& node, const std::string& file, const std::string& path) {
  const auto child_path = [&path](const std::string& key) {
    return path.empty() ? key : path + "." + key;
  };
  if (node.IsMap()) {
    std::map<std::string, std::string> first_line;  // key -> line of its first occurrence
    for (const auto& item : node) {
      const std::string key = item.first.IsScalar() ? item.first.Scalar() : "(complex key)";
      const auto [it, inserted] = first_line.emplace(key, lineOf(item.first));
      if (!inserted) {
        throw BoardError(file + ": " + child_path(key) + ": duplicate key (lines " + it->second +
                         " and " + lineOf(item.first) + "): expected each key once");
      }
      rejectDuplicateKeys(item.second, file, child_path(key));
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      rejectDuplicateKeys(node[i], file, path + "[" + std::to_string(i) + "]");
    }
  }
}

YamlField::YamlField(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

std::string YamlField::valueText() const {
  if (!node_.IsDefined() || node_.IsNull()) return "(missing)";
  if (node_.IsScalar()) return "'" + node_.Scalar() + "'";
  YAML::Emitter emitter;
  emitter << YAML::Flow << node_;
  // One line, and short: a whole drive list does not help the reader find the field.
  std::string text;
  for (const char c : std::string(emitter.c_str())) {
    const char flat = c == '\n' ? ' ' : c;
    if (!(flat == ' ' && !text.empty() && text.back() == ' ')) text += flat;
  }
  constexpr std::size_t kMaxValueText = 120;
  if (text.size() > kMaxValueText) text = text.substr(0, kMaxValueText - 3) + "...";
  return text;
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
  if (hasLeadingZero(node_.Scalar())) fail(kNoLeadingZero);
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
  if (hasLeadingZero(raw)) fail(kNoLeadingZero);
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
