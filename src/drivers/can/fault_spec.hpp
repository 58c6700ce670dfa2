#pragma once
// The fault injector's spec: rules separated by ';', each rule a fault with its value and
// options separated by ',', optionally restricted to ids with '@'.
//   drop=0.1,seed=3             drop 10% of frames (both directions), seeded
//   delay=2ms@0x181             delay frames with id 0x181 by 2 ms
//   duplicate=0.05,dir=tx       send 5% of our frames twice
//   corrupt=0.01@0x180-0x1ff    flip one data bit in 1% of frames with ids in the range
//   reorder=0.2                 swap 20% of frames with the one after
//   babble=0x001,period=100us,len=8,at=1s    a babbling node: floods id 0x001 from t=1 s
//   busoff=500ms,for=100ms      the controller goes bus-off at 500 ms for 100 ms
//   silent=2s                   from 2 s the node neither sends nor receives
// Options: seed=<u64>, dir=rx|tx|both, at=<time> (start), for=<time> (length), p=<prob> (delay).
// Times need a unit: ns, us, ms, s. Times are relative to when the injector is created.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace ius::can {

enum class FaultKind { kDrop, kDelay, kDuplicate, kCorrupt, kReorder, kBabble, kBusOff, kSilent };
enum class FaultDirection { kBoth, kRx, kTx };

struct FaultRule {
  FaultKind kind = FaultKind::kDrop;
  double probability = 1.0;     // drop/duplicate/corrupt/reorder/delay
  std::int64_t delay_ns = 0;    // delay
  std::uint32_t babble_id = 0;  // babble
  std::int64_t babble_period_ns = 100000;
  std::uint8_t babble_len = 8;
  std::int64_t start_ns = 0;      // at=, or the value of busoff= / silent=
  std::int64_t duration_ns = -1;  // for=; -1 = forever
  FaultDirection direction = FaultDirection::kBoth;
  std::uint32_t id_low = 0;  // '@' selector, inclusive
  std::uint32_t id_high = 0x1FFFFFFF;
  std::uint64_t seed = 1;

  bool matchesId(std::uint32_t id) const { return id >= id_low && id <= id_high; }
  bool activeAt(std::int64_t t) const {
    return t >= start_ns && (duration_ns < 0 || t < start_ns + duration_ns);
  }
};

class FaultSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Parses a spec; throws FaultSpecError naming the rule, the field and the value.
std::vector<FaultRule> parseFaultSpec(std::string_view spec);
// "10ms" -> 10'000'000; throws FaultSpecError naming `field` on a bad value.
std::int64_t parseDuration(std::string_view text, std::string_view field);

}  // namespace ius::can
