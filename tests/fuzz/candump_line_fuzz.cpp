// Fuzz target: the candump log line parser (can/candump_log.hpp parseCandumpLine), line by line
// over the input. Oracle: a parsed entry or an error, never both or neither; a parsed frame has a
// length its kind allows, and formatting it and parsing the result gives the same frame back.
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "drivers/can/candump_log.hpp"
#include "fuzz_support.hpp"

using namespace ius;

namespace {

bool sameFrame(const can::Frame& a, const can::Frame& b) {
  // An error frame is written with its error class bits only (CAN_ERR_FLAG in an 8-digit id).
  const canid_t mask = a.isError() ? (CAN_ERR_MASK | CAN_ERR_FLAG) : ~canid_t{0};
  return (a.raw.can_id & mask) == (b.raw.can_id & mask) && a.raw.len == b.raw.len && a.fd == b.fd &&
         (!a.fd || a.raw.flags == b.raw.flags) &&
         std::memcmp(a.raw.data, b.raw.data, a.raw.len) == 0;
}

void checkLine(std::string_view line) {
  std::string error;
  const std::optional<can::LogEntry> entry = can::parseCandumpLine(line, &error);
  if (entry.has_value() == !error.empty()) std::abort();
  if (!entry) return;
  const can::Frame& frame = entry->frame;
  if (frame.fd ? frame.raw.len > can::kFdMaxLen : frame.raw.len > can::kClassicMaxLen) std::abort();
  const std::string again = can::formatCandumpLine(frame, entry->interface);
  std::string again_error;
  const std::optional<can::LogEntry> reparsed = can::parseCandumpLine(again, &again_error);
  if (!reparsed || reparsed->interface != entry->interface || !sameFrame(reparsed->frame, frame)) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = text.find('\n', start);
    const std::size_t stop = end == std::string_view::npos ? text.size() : end;
    checkLine(text.substr(start, stop - start));
    if (end == std::string_view::npos) break;
    start = end + 1;
  }
  return 0;
}
