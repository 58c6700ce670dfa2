#include "drivers/can/fault_injecting_port.hpp"

namespace ius::can {

namespace {
// A reordered frame waits at most this long for a successor before it goes out anyway.
constexpr std::int64_t kReorderHoldNs = 5 * kNsPerMs;
}  // namespace

double FaultInjectingPort::Rng::uniform() {
  // splitmix64: small, fast, and the same sequence on every platform for a given seed.
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * (1.0 / 9007199254740992.0);
}

FaultInjectingPort::FaultInjectingPort(Port& inner, std::vector<FaultRule> rules,
                                       const Clock& clock)
    : inner_(inner), rules_(std::move(rules)), clock_(clock), start_ns_(clock.nowNs()) {
  for (const auto& rule : rules_) {
    rngs_.push_back(Rng{rule.seed});
    next_babble_.push_back(rule.start_ns);
  }
}

FaultInjectingPort::FaultInjectingPort(Port& inner, std::string_view spec, const Clock& clock)
    : FaultInjectingPort(inner, parseFaultSpec(spec), clock) {}

bool FaultInjectingPort::applies(const FaultRule& rule, const Frame& frame, bool tx,
                                 std::int64_t t) const {
  if (rule.direction == FaultDirection::kRx && tx) return false;
  if (rule.direction == FaultDirection::kTx && !tx) return false;
  return rule.activeAt(t) && rule.matchesId(frame.id());
}

bool FaultInjectingPort::chance(std::size_t i) {
  return rngs_[i].uniform() < rules_[i].probability;
}

bool FaultInjectingPort::busOff(std::int64_t t) const {
  for (const auto& rule : rules_) {
    if (rule.kind == FaultKind::kBusOff && rule.activeAt(t)) return true;
  }
  return false;
}

bool FaultInjectingPort::silent(std::int64_t t, bool tx) const {
  for (const auto& rule : rules_) {
    if (rule.kind != FaultKind::kSilent || !rule.activeAt(t)) continue;
    if (rule.direction == FaultDirection::kBoth || (rule.direction == FaultDirection::kTx) == tx)
      return true;
  }
  return false;
}

FaultInjectingPort::Held* FaultInjectingPort::earliestDue(std::array<Held, kHoldCapacity>& queue,
                                                          std::int64_t now) {
  Held* best = nullptr;
  for (auto& slot : queue) {
    if (!slot.used || slot.due_ns > now) continue;
    if (!best || slot.due_ns < best->due_ns ||
        (slot.due_ns == best->due_ns && slot.order < best->order)) {
      best = &slot;
    }
  }
  return best;
}

void FaultInjectingPort::hold(std::array<Held, kHoldCapacity>& queue, const Frame& frame,
                              std::int64_t due) {
  for (auto& slot : queue) {
    if (!slot.used) {
      slot = Held{frame, due, next_order_++, true};
      return;
    }
  }
  ++faults_.queue_overflow;
}

void FaultInjectingPort::process(const Frame& in, bool tx, std::int64_t t,
                                 std::array<Held, kHoldCapacity>& out, Held& reorder_slot) {
  Frame frame = in;
  std::int64_t delay = 0;
  int copies = 1;
  bool reorder = false;
  for (std::size_t i = 0; i < rules_.size(); ++i) {
    const FaultRule& rule = rules_[i];
    if (!applies(rule, frame, tx, t)) continue;
    switch (rule.kind) {
      case FaultKind::kDrop:
        if (chance(i)) {
          ++faults_.dropped;
          return;
        }
        break;
      case FaultKind::kDuplicate:
        if (chance(i)) {
          ++faults_.duplicated;
          copies = 2;
        }
        break;
      case FaultKind::kCorrupt:
        if (chance(i)) {
          ++faults_.corrupted;
          const double u = rngs_[i].uniform();
          if (frame.raw.len > 0) {
            const int bit = static_cast<int>(u * frame.raw.len * 8);
            frame.raw.data[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
          } else {
            frame.raw.can_id ^= 1u;
          }
        }
        break;
      case FaultKind::kDelay:
        if (chance(i)) {
          ++faults_.delayed;
          delay += rule.delay_ns;
        }
        break;
      case FaultKind::kReorder:
        if (chance(i)) reorder = true;
        break;
      default:
        break;
    }
  }
  const std::int64_t now = start_ns_ + t;
  if (reorder && !reorder_slot.used) {
    ++faults_.reordered;
    reorder_slot = Held{frame, now + kReorderHoldNs, next_order_++, true};
    return;
  }
  for (int c = 0; c < copies; ++c) hold(out, frame, now + delay);
  if (reorder_slot.used) {
    // The held frame goes out after its successor: that is the reordering.
    hold(out, reorder_slot.frame, now + delay);
    reorder_slot.used = false;
  }
}

void FaultInjectingPort::babble(std::int64_t t) {
  for (std::size_t i = 0; i < rules_.size(); ++i) {
    const FaultRule& rule = rules_[i];
    if (rule.kind != FaultKind::kBabble) continue;
    int burst = 0;
    while (next_babble_[i] <= t && rule.activeAt(next_babble_[i]) && burst < kHoldCapacity) {
      Frame junk;
      junk.raw.can_id = rule.babble_id;
      junk.raw.len = rule.babble_len;
      for (int b = 0; b < junk.raw.len; ++b) junk.raw.data[b] = 0xAA;
      if (inner_.send(junk) != SendStatus::kOk) break;
      ++faults_.babbled;
      ++burst;
      next_babble_[i] += rule.babble_period_ns;
    }
    // A babbler that fell far behind does not catch up with a burst later.
    if (next_babble_[i] < t - rule.babble_period_ns * kHoldCapacity) next_babble_[i] = t;
  }
}

void FaultInjectingPort::pumpTx(std::int64_t t) {
  const std::int64_t now = start_ns_ + t;
  if (tx_reorder_.used && tx_reorder_.due_ns <= now) {
    hold(tx_hold_, tx_reorder_.frame, now);
    tx_reorder_.used = false;
  }
  while (Held* slot = earliestDue(tx_hold_, now)) {
    if (inner_.send(slot->frame) == SendStatus::kQueueFull) break;  // retry on the next pump
    slot->used = false;
  }
  babble(t);
}

SendStatus FaultInjectingPort::send(const Frame& frame) {
  const std::int64_t t = elapsed();
  if (busOff(t)) {
    ++faults_.refused_bus_off;
    return SendStatus::kBusOff;
  }
  if (silent(t, true)) {
    ++faults_.silenced;
    return SendStatus::kOk;  // the node believes it sent; nothing reaches the bus
  }
  if (!isTransmittable(frame)) return SendStatus::kInvalidFrame;
  process(frame, true, t, tx_hold_, tx_reorder_);
  pumpTx(t);
  return SendStatus::kOk;
}

bool FaultInjectingPort::receive(Frame& frame) {
  const std::int64_t t = elapsed();
  pumpTx(t);
  const bool off = busOff(t);
  if (off && !was_bus_off_) ++bus_off_entries_;
  was_bus_off_ = off;
  Frame in;
  for (int n = 0; n < kHoldCapacity / 2 && inner_.receive(in); ++n) {
    if (off || silent(t, false)) {
      ++faults_.silenced;
      continue;
    }
    process(in, false, t, rx_hold_, rx_reorder_);
  }
  const std::int64_t now = start_ns_ + t;
  if (rx_reorder_.used && rx_reorder_.due_ns <= now) {
    hold(rx_hold_, rx_reorder_.frame, now);
    rx_reorder_.used = false;
  }
  // Deliver the earliest-due frame that is due.
  Held* best = earliestDue(rx_hold_, now);
  if (!best) return false;
  frame = best->frame;
  best->used = false;
  return true;
}

PortStatistics FaultInjectingPort::statistics() const {
  PortStatistics s = inner_.statistics();
  s.bus_off_events += bus_off_entries_;
  return s;
}

BusState FaultInjectingPort::state() const {
  return busOff(elapsed()) ? BusState::kBusOff : inner_.state();
}

}  // namespace ius::can
