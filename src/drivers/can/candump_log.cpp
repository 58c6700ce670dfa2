#include "drivers/can/candump_log.hpp"

#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace ius::can {

namespace {

constexpr char kHex[] = "0123456789ABCDEF";

int hexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::optional<LogEntry> failParse(std::string* error, std::string message) {
  if (error) *error = std::move(message);
  return std::nullopt;
}

}  // namespace

std::string formatCandumpLine(const Frame& frame, std::string_view interface) {
  char head[64];
  const std::int64_t ts = frame.timestamp_ns;
  const long long sec = ts / 1000000000;
  const long long usec = (ts % 1000000000) / 1000;
  std::snprintf(head, sizeof head, "(%010lld.%06lld) ", sec, usec);
  std::string line(head);
  line.append(interface);
  line.push_back(' ');
  char id[16];
  if (frame.isExtended() || frame.isError()) {
    const std::uint32_t value = frame.isError() ? (frame.raw.can_id & (CAN_ERR_MASK | CAN_ERR_FLAG))
                                                : (frame.raw.can_id & CAN_EFF_MASK);
    std::snprintf(id, sizeof id, "%08X", value);
  } else {
    std::snprintf(id, sizeof id, "%03X", frame.raw.can_id & CAN_SFF_MASK);
  }
  line.append(id);
  line.push_back('#');
  if (frame.fd) {
    line.push_back('#');
    line.push_back(kHex[frame.raw.flags & 0x0F]);
  } else if (frame.isRemote()) {
    line.push_back('R');
    if (frame.raw.len > 0) line.push_back(kHex[frame.raw.len & 0x0F]);
    return line;
  }
  for (int i = 0; i < frame.raw.len; ++i) {
    line.push_back(kHex[frame.raw.data[i] >> 4]);
    line.push_back(kHex[frame.raw.data[i] & 0x0F]);
  }
  return line;
}

std::optional<LogEntry> parseCandumpLine(std::string_view line, std::string* error) {
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r' || line.back() == ' '))
    line.remove_suffix(1);
  if (line.size() < 3 || line.front() != '(')
    return failParse(error, "expected '(' timestamp at the start");
  const auto close = line.find(')');
  if (close == std::string_view::npos) return failParse(error, "timestamp has no ')'");
  const std::string_view stamp = line.substr(1, close - 1);
  const auto dot = stamp.find('.');
  if (dot == std::string_view::npos)
    return failParse(error, "timestamp '" + std::string(stamp) + "' has no '.'");
  long long sec = 0, frac = 0;
  const std::string_view sec_text = stamp.substr(0, dot);
  const std::string_view frac_text = stamp.substr(dot + 1);
  // Both parts whole unsigned decimals ("12x.5y" and "-1.5" are not timestamps).
  const auto whole = [](std::string_view text, long long& value) {
    if (text.empty() || text.front() == '-' || text.front() == '+') return false;
    const auto parsed = std::from_chars(text.data(), text.data() + text.size(), value);
    return parsed.ec == std::errc() && parsed.ptr == text.data() + text.size();
  };
  if (!whole(sec_text, sec) || frac_text.size() > 9 || !whole(frac_text, frac)) {
    return failParse(error, "timestamp '" + std::string(stamp) + "' is not <seconds>.<fraction>");
  }
  for (std::size_t i = frac_text.size(); i < 9; ++i) frac *= 10;
  // In int64 nanoseconds: at most 9223372036.854775807 s.
  constexpr long long kMaxSeconds = INT64_MAX / 1000000000;
  if (sec > kMaxSeconds || (sec == kMaxSeconds && frac > INT64_MAX % 1000000000)) {
    return failParse(error, "timestamp '" + std::string(stamp) +
                                "' is beyond the int64 nanosecond range (9223372036.854775807 s)");
  }
  std::string_view rest = line.substr(close + 1);
  while (!rest.empty() && rest.front() == ' ') rest.remove_prefix(1);
  const auto space = rest.find(' ');
  if (space == std::string_view::npos)
    return failParse(error, "expected '<interface> <frame>' after the timestamp");
  LogEntry entry;
  entry.interface = std::string(rest.substr(0, space));
  std::string_view text = rest.substr(space + 1);
  if (const auto trailing = text.find(' '); trailing != std::string_view::npos)
    text = text.substr(0, trailing);
  const auto hash = text.find('#');
  if (hash == std::string_view::npos || hash == 0)
    return failParse(error, "frame '" + std::string(text) + "' has no '<id>#'");
  std::uint32_t id = 0;
  for (std::size_t i = 0; i < hash; ++i) {
    const int v = hexValue(text[i]);
    if (v < 0) return failParse(error, "id '" + std::string(text.substr(0, hash)) + "' is not hex");
    id = (id << 4) | static_cast<std::uint32_t>(v);
  }
  Frame& frame = entry.frame;
  if (hash == 3) {
    if (id > CAN_SFF_MASK)
      return failParse(error,
                       "standard id " + std::string(text.substr(0, hash)) + " exceeds 0x7FF");
    frame.raw.can_id = id;
  } else if (hash == 8) {
    // An 8-digit id is an extended id, or an error frame (0x20000000 | its class bits); the RTR
    // and EFF flag bits are never part of the text (candump writes RTR as 'R').
    const std::string id_text(text.substr(0, hash));
    if ((id & CAN_ERR_FLAG) != 0) {
      if ((id & ~(CAN_ERR_FLAG | CAN_ERR_MASK)) != 0) {
        return failParse(error, "error frame id " + id_text + " has bits beyond 0x3FFFFFFF");
      }
      frame.raw.can_id = id;
    } else {
      if (id > CAN_EFF_MASK) {
        return failParse(error, "extended id " + id_text + " exceeds 0x1FFFFFFF");
      }
      frame.raw.can_id = id | CAN_EFF_FLAG;
    }
  } else {
    return failParse(error,
                     "id '" + std::string(text.substr(0, hash)) + "' must have 3 or 8 hex digits");
  }
  std::string_view data = text.substr(hash + 1);
  std::size_t max_len = kClassicMaxLen;
  if (!data.empty() && data.front() == '#') {
    if (data.size() < 2 || hexValue(data[1]) < 0)
      return failParse(error, "CAN FD frame needs a flags digit after '##'");
    frame.fd = true;
    frame.raw.flags = static_cast<std::uint8_t>(hexValue(data[1]));
    data.remove_prefix(2);
    max_len = kFdMaxLen;
  } else if (!data.empty() && (data.front() == 'R' || data.front() == 'r')) {
    if (frame.isError()) return failParse(error, "an error frame cannot be a remote frame");
    frame.raw.can_id |= CAN_RTR_FLAG;
    if (data.size() > 1) {
      const int len = hexValue(data[1]);
      if (len < 0 || len > 8)
        return failParse(error,
                         "remote frame length '" + std::string(data.substr(1)) + "' is not 0..8");
      frame.raw.len = static_cast<std::uint8_t>(len);
    }
    frame.timestamp_ns = sec * 1000000000 + frac;
    return entry;
  }
  if (data.size() % 2 != 0 || data.size() / 2 > max_len) {
    return failParse(error, "data '" + std::string(data) + "' is not whole bytes within " +
                                std::to_string(max_len));
  }
  for (std::size_t i = 0; i < data.size() / 2; ++i) {
    const int hi = hexValue(data[2 * i]), lo = hexValue(data[2 * i + 1]);
    if (hi < 0 || lo < 0) return failParse(error, "data '" + std::string(data) + "' is not hex");
    frame.raw.data[i] = static_cast<std::uint8_t>((hi << 4) | lo);
  }
  frame.raw.len = static_cast<std::uint8_t>(data.size() / 2);
  if (frame.fd && !isValidFdLength(frame.raw.len)) {
    return failParse(
        error, "CAN FD length " + std::to_string(frame.raw.len) + " is not a valid FD length");
  }
  frame.timestamp_ns = sec * 1000000000 + frac;
  return entry;
}

CandumpWriter::CandumpWriter(const std::string& path) : file_(std::fopen(path.c_str(), "w")) {
  if (!file_)
    throw std::runtime_error("candump log '" + path +
                             "': cannot open for writing: " + std::strerror(errno));
}

CandumpWriter::~CandumpWriter() {
  if (file_) std::fclose(file_);
}

void CandumpWriter::write(const Frame& frame, std::string_view interface) {
  const std::string line = formatCandumpLine(frame, interface);
  std::fwrite(line.data(), 1, line.size(), file_);
  std::fputc('\n', file_);
  ++lines_;
}

void CandumpWriter::flush() {
  std::fflush(file_);
}

std::vector<LogEntry> readCandumpFile(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error("candump log '" + path + "': cannot open: " + std::strerror(errno));
  std::vector<LogEntry> entries;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::string error;
    auto entry = parseCandumpLine(line, &error);
    if (!entry) {
      throw std::runtime_error("candump log '" + path + "' line " + std::to_string(number) + ": " +
                               error + " in '" + line + "'");
    }
    entries.push_back(std::move(*entry));
  }
  return entries;
}

CandumpPlayerPort::CandumpPlayerPort(std::vector<LogEntry> entries, std::string interface,
                                     const Clock& clock, bool paced)
    : entries_(std::move(entries)),
      interface_(std::move(interface)),
      name_("candump:" + interface_),
      clock_(clock),
      paced_(paced) {}

SendStatus CandumpPlayerPort::send(const Frame&) {
  counters_.add(counters_.tx_frames);
  return SendStatus::kOk;
}

bool CandumpPlayerPort::receive(Frame& frame) {
  while (next_ < entries_.size() && !interface_.empty() && entries_[next_].interface != interface_)
    ++next_;
  if (next_ >= entries_.size()) return false;
  const LogEntry& entry = entries_[next_];
  const std::int64_t now = clock_.nowNs();
  if (!started_) {
    started_ = true;
    start_clock_ = now;
    start_log_ = entry.frame.timestamp_ns;
  }
  const std::int64_t due = start_clock_ + (entry.frame.timestamp_ns - start_log_);
  if (paced_ && due > now) return false;
  frame = entry.frame;
  frame.timestamp_ns = paced_ ? due : now;
  ++next_;
  counters_.add(frame.isError() ? counters_.error_frames : counters_.rx_frames);
  return true;
}

}  // namespace ius::can
