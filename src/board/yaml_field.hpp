#pragma once
// A YAML node together with where it came from, so every validation error can name the file,
// the field path and the value. Start-up only.
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "board/board.hpp"

namespace ius::board {

class YamlField {
 public:
  YamlField(YAML::Node node, std::string file, std::string path);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  bool isMap() const { return node_.IsMap(); }

  // A required member of a mapping; a missing one is an error.
  YamlField at(const std::string& key) const;
  // An optional member; empty when absent.
  std::optional<YamlField> find(const std::string& key) const;
  // Rejects members other than `allowed` (catches misspelt keys instead of silently ignoring).
  void allowKeys(std::initializer_list<const char*> allowed) const;
  std::vector<YamlField> sequence() const;

  std::string text() const;
  bool boolean() const;
  double number() const;
  double positive() const;     // > 0
  double nonNegative() const;  // >= 0
  double numberIn(double low, double high) const;
  long integerIn(long low, long high) const;
  // A fixed-length list of numbers.
  template <int N>
  Eigen::Matrix<double, N, 1> vector() const;
  Vector3 unitVector() const;
  std::string oneOf(std::initializer_list<const char*> choices) const;

  // Throws BoardError: "<file>: <path> = <value>: expected <expected>".
  [[noreturn]] void fail(const std::string& expected) const;
  // Numbers: a leading zero ("010") is refused, since YAML 1.1 and std::stol read it as octal 8
  // where the author meant 10; hex (0x..) stays allowed for CAN ids.

 private:
  std::string valueText() const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
};

// Throws BoardError naming the path and both lines when a mapping anywhere below `node` holds a
// key twice: yaml-cpp keeps both, and a lookup silently takes one of them.
void rejectDuplicateKeys(const YAML::Node& node, const std::string& file, const std::string& path);

template <int N>
Eigen::Matrix<double, N, 1> YamlField::vector() const {
  const std::string expected = "a list of " + std::to_string(N) + " numbers";
  if (!node_.IsSequence() || static_cast<int>(node_.size()) != N) fail(expected);
  Eigen::Matrix<double, N, 1> out;
  for (int i = 0; i < N; ++i) {
    out[i] = YamlField(node_[i], file_, path_ + "[" + std::to_string(i) + "]").number();
  }
  return out;
}

}  // namespace ius::board
