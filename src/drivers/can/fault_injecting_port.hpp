#pragma once
// Wraps any port and injects the faults a spec describes (see fault_spec.hpp) into what it
// sends and what it receives. Statically sized: after construction nothing allocates.
#include <array>
#include <cstdint>
#include <string_view>
#include <vector>

#include "drivers/can/can_port.hpp"
#include "drivers/can/clock.hpp"
#include "drivers/can/fault_spec.hpp"

namespace ius::can {

struct FaultStatistics {
  std::uint64_t dropped = 0;
  std::uint64_t delayed = 0;
  std::uint64_t duplicated = 0;
  std::uint64_t corrupted = 0;
  std::uint64_t reordered = 0;
  std::uint64_t babbled = 0;
  std::uint64_t silenced = 0;
  std::uint64_t refused_bus_off = 0;
  std::uint64_t queue_overflow = 0;  // a delayed frame that did not fit the holding queue
};

class FaultInjectingPort final : public Port {
 public:
  static constexpr int kHoldCapacity = 128;

  // Time zero of the spec is the clock's time at construction.
  FaultInjectingPort(Port& inner, std::vector<FaultRule> rules, const Clock& clock);
  FaultInjectingPort(Port& inner, std::string_view spec, const Clock& clock);

  SendStatus send(const Frame& frame) override;
  bool receive(Frame& frame) override;
  PortStatistics statistics() const override;
  BusState state() const override;
  bool fdEnabled() const override { return inner_.fdEnabled(); }
  const char* name() const override { return inner_.name(); }

  const FaultStatistics& faults() const { return faults_; }

 private:
  struct Held {
    Frame frame;
    std::int64_t due_ns;
    std::uint64_t order;  // insertion order: equal due times keep their order
    bool used;
  };
  static Held* earliestDue(std::array<Held, kHoldCapacity>& queue, std::int64_t now);
  struct Rng {
    std::uint64_t state;
    double uniform();
  };

  std::int64_t elapsed() const { return clock_.nowNs() - start_ns_; }
  bool applies(const FaultRule& rule, const Frame& frame, bool tx, std::int64_t t) const;
  bool chance(std::size_t rule_index);
  bool busOff(std::int64_t t) const;
  bool silent(std::int64_t t, bool tx) const;
  // Runs a frame through the per-frame rules; puts the results on `out` with their due times.
  void process(const Frame& frame, bool tx, std::int64_t t, std::array<Held, kHoldCapacity>& out,
               Held& reorder_slot);
  void hold(std::array<Held, kHoldCapacity>& queue, const Frame& frame, std::int64_t due);
  void pumpTx(std::int64_t t);
  void babble(std::int64_t t);

  Port& inner_;
  std::vector<FaultRule> rules_;
  std::vector<Rng> rngs_;
  std::vector<std::int64_t> next_babble_;
  const Clock& clock_;
  std::int64_t start_ns_;
  std::array<Held, kHoldCapacity> tx_hold_{};
  std::array<Held, kHoldCapacity> rx_hold_{};
  Held tx_reorder_{};
  Held rx_reorder_{};
  FaultStatistics faults_;
  std::uint64_t bus_off_entries_ = 0;
  std::uint64_t next_order_ = 0;
  bool was_bus_off_ = false;
};

}  // namespace ius::can
