#include "drivers/can/can_port.hpp"

namespace ius::can {

PortStatistics PortCounters::snapshot() const {
  PortStatistics s;
  s.tx_frames = tx_frames.load(std::memory_order_relaxed);
  s.rx_frames = rx_frames.load(std::memory_order_relaxed);
  s.tx_queue_full = tx_queue_full.load(std::memory_order_relaxed);
  s.tx_errors = tx_errors.load(std::memory_order_relaxed);
  s.rx_overflow = rx_overflow.load(std::memory_order_relaxed);
  s.error_frames = error_frames.load(std::memory_order_relaxed);
  s.bus_off_events = bus_off_events.load(std::memory_order_relaxed);
  return s;
}

}  // namespace ius::can
