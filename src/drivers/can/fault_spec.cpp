#include "drivers/can/fault_spec.hpp"

#include <charconv>
#include <cstdlib>

namespace ius::can {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

[[noreturn]] void fail(std::string_view rule, std::string_view field, std::string_view value,
                       std::string_view expected) {
  throw FaultSpecError("fault spec rule '" + std::string(rule) + "': " + std::string(field) +
                       " = '" + std::string(value) + "': expected " + std::string(expected));
}

double parseProbability(std::string_view rule, std::string_view field, std::string_view text) {
  std::string copy(text);
  char* end = nullptr;
  const double p = std::strtod(copy.c_str(), &end);
  if (copy.empty() || *end != '\0' || !(p >= 0.0 && p <= 1.0))
    fail(rule, field, text, "a probability in [0, 1]");
  return p;
}

std::uint64_t parseUnsigned(std::string_view rule, std::string_view field, std::string_view text,
                            std::uint64_t max) {
  int base = 10;
  if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
    text.remove_prefix(2);
    base = 16;
  }
  std::uint64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v, base);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v > max) {
    fail(rule, field, text, "an integer (decimal or 0x hex) up to " + std::to_string(max));
  }
  return v;
}

void parseSelector(std::string_view rule, std::string_view sel, FaultRule& out) {
  const auto dash = sel.find('-');
  if (dash == std::string_view::npos) {
    out.id_low = out.id_high =
        static_cast<std::uint32_t>(parseUnsigned(rule, "@id", sel, 0x1FFFFFFF));
  } else {
    out.id_low =
        static_cast<std::uint32_t>(parseUnsigned(rule, "@id", sel.substr(0, dash), 0x1FFFFFFF));
    out.id_high =
        static_cast<std::uint32_t>(parseUnsigned(rule, "@id", sel.substr(dash + 1), 0x1FFFFFFF));
    if (out.id_high < out.id_low) fail(rule, "@id", sel, "a range low-high with low <= high");
  }
}

}  // namespace

std::int64_t parseDuration(std::string_view text, std::string_view field) {
  text = trim(text);
  std::size_t digits = 0;
  while (digits < text.size() &&
         ((text[digits] >= '0' && text[digits] <= '9') || text[digits] == '.'))
    ++digits;
  const std::string number(text.substr(0, digits));
  const std::string_view unit = text.substr(digits);
  double scale = 0;
  if (unit == "ns")
    scale = 1;
  else if (unit == "us")
    scale = 1e3;
  else if (unit == "ms")
    scale = 1e6;
  else if (unit == "s")
    scale = 1e9;
  char* end = nullptr;
  const double v = std::strtod(number.c_str(), &end);
  if (number.empty() || *end != '\0' || scale == 0 || v < 0) {
    throw FaultSpecError("fault spec: " + std::string(field) + " = '" + std::string(text) +
                         "': expected a non-negative time with a unit (ns, us, ms, s), e.g. 2ms");
  }
  return static_cast<std::int64_t>(v * scale + 0.5);
}

std::vector<FaultRule> parseFaultSpec(std::string_view spec) {
  std::vector<FaultRule> rules;
  while (!spec.empty()) {
    const auto semi = spec.find(';');
    const std::string_view rule_text = trim(spec.substr(0, semi));
    spec = semi == std::string_view::npos ? std::string_view{} : spec.substr(semi + 1);
    if (rule_text.empty()) continue;
    FaultRule rule;
    bool first = true;
    std::string_view rest = rule_text;
    while (!rest.empty()) {
      const auto comma = rest.find(',');
      std::string_view item = trim(rest.substr(0, comma));
      rest = comma == std::string_view::npos ? std::string_view{} : rest.substr(comma + 1);
      if (const auto at = item.find('@'); at != std::string_view::npos) {
        parseSelector(rule_text, trim(item.substr(at + 1)), rule);
        item = trim(item.substr(0, at));
      }
      const auto eq = item.find('=');
      const std::string_view key = trim(item.substr(0, eq));
      const std::string_view value =
          eq == std::string_view::npos ? std::string_view{} : trim(item.substr(eq + 1));
      if (first) {
        first = false;
        if (value.empty()) fail(rule_text, key, value, "<fault>=<value>");
        if (key == "drop")
          rule.kind = FaultKind::kDrop, rule.probability = parseProbability(rule_text, key, value);
        else if (key == "duplicate")
          rule.kind = FaultKind::kDuplicate,
          rule.probability = parseProbability(rule_text, key, value);
        else if (key == "corrupt")
          rule.kind = FaultKind::kCorrupt,
          rule.probability = parseProbability(rule_text, key, value);
        else if (key == "reorder")
          rule.kind = FaultKind::kReorder,
          rule.probability = parseProbability(rule_text, key, value);
        else if (key == "delay")
          rule.kind = FaultKind::kDelay, rule.delay_ns = parseDuration(value, "delay");
        else if (key == "babble") {
          rule.kind = FaultKind::kBabble;
          rule.babble_id = static_cast<std::uint32_t>(parseUnsigned(rule_text, key, value, 0x7FF));
        } else if (key == "busoff")
          rule.kind = FaultKind::kBusOff, rule.start_ns = parseDuration(value, "busoff");
        else if (key == "silent")
          rule.kind = FaultKind::kSilent, rule.start_ns = parseDuration(value, "silent");
        else
          fail(rule_text, "fault", key,
               "one of drop, delay, duplicate, corrupt, reorder, babble, busoff, silent");
        continue;
      }
      if (key == "seed")
        rule.seed = parseUnsigned(rule_text, key, value, UINT64_MAX);
      else if (key == "p")
        rule.probability = parseProbability(rule_text, key, value);
      else if (key == "at")
        rule.start_ns = parseDuration(value, "at");
      else if (key == "for")
        rule.duration_ns = parseDuration(value, "for");
      else if (key == "period") {
        rule.babble_period_ns = parseDuration(value, "period");
        if (rule.babble_period_ns <= 0) fail(rule_text, key, value, "a period > 0");
      } else if (key == "len")
        rule.babble_len = static_cast<std::uint8_t>(parseUnsigned(rule_text, key, value, 8));
      else if (key == "dir") {
        if (value == "rx")
          rule.direction = FaultDirection::kRx;
        else if (value == "tx")
          rule.direction = FaultDirection::kTx;
        else if (value == "both")
          rule.direction = FaultDirection::kBoth;
        else
          fail(rule_text, key, value, "rx, tx or both");
      } else {
        fail(rule_text, "option", key, "one of seed, p, at, for, period, len, dir");
      }
    }
    rules.push_back(rule);
  }
  return rules;
}

}  // namespace ius::can
