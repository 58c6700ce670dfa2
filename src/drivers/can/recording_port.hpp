#pragma once
// Recording a bus without the protocol code knowing (the Zephyr pattern: a decorator between
// the protocol and its backend; the master, the F/T driver and the emulators see a plain Port).
//
//   RecordingPort   wraps a Port: every frame it sends (accepted by the inner port, stamped
//                   with the clock when queued) and every frame it receives (with its receive
//                   stamp) is copied into a FrameTap. RT-safe: no allocation, lock or system
//                   call; a full tap drops the copy (counted), never the frame.
//   FrameTap        a preallocated single-producer single-consumer ring of frames: the port's
//                   user (the RT thread) produces, the recorder's thread consumes.
//   CandumpRecorder one candump log per bus (`<dir>/<bus>.log`, the can-utils format python-can
//                   reads: candump_log.hpp), the bus name as the channel, written by its own
//                   non-RT thread that drains the taps every few ms; stop() drains and flushes.
//
// Record one port per bus and the log holds the whole bus as that node sees it: what it sent
// and everything the others sent (a virtual bus or SocketCAN delivers every other node's frame).
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "drivers/can/can_port.hpp"
#include "drivers/can/candump_log.hpp"
#include "drivers/can/clock.hpp"

namespace ius::can {

class FrameTap {
 public:
  explicit FrameTap(std::size_t capacity);  // rounded up to a power of two; allocates
  FrameTap(const FrameTap&) = delete;
  FrameTap& operator=(const FrameTap&) = delete;
  // Producer side (one thread at a time). False, and counted, when the ring is full.
  bool push(const Frame& frame) noexcept;
  // Consumer side.
  bool pop(Frame& frame) noexcept;
  std::uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

 private:
  std::vector<Frame> slots_;
  std::size_t mask_;
  std::atomic<std::size_t> head_{0};  // next write (producer)
  std::atomic<std::size_t> tail_{0};  // next read (consumer)
  std::atomic<std::uint64_t> dropped_{0};
};

class RecordingPort final : public Port {
 public:
  RecordingPort(Port& inner, FrameTap& tap, const Clock& clock);
  SendStatus send(const Frame& frame) override;
  bool receive(Frame& frame) override;
  PortStatistics statistics() const override { return inner_.statistics(); }
  BusState state() const override { return inner_.state(); }
  bool fdEnabled() const override { return inner_.fdEnabled(); }
  const char* name() const override { return inner_.name(); }

 private:
  Port& inner_;
  FrameTap& tap_;
  const Clock& clock_;
};

class CandumpRecorder {
 public:
  // `epoch_offset_ns` is added to every stamp (the wall clock's epoch for CLOCK_MONOTONIC
  // stamps; 0 keeps simulated time, so the logs of ius-sim and ius-control line up).
  // Creates the directory if needed; throws std::runtime_error naming it.
  explicit CandumpRecorder(std::string directory, std::int64_t epoch_offset_ns = 0,
                           std::size_t tap_capacity = 8192);
  ~CandumpRecorder();
  CandumpRecorder(const CandumpRecorder&) = delete;
  CandumpRecorder& operator=(const CandumpRecorder&) = delete;

  // Opens `<directory>/<bus>.log` (truncated) and returns its tap. Before start() only.
  // Throws std::runtime_error naming the path.
  FrameTap& addBus(const std::string& bus);
  void start();  // the writer thread
  void stop();   // drains every tap, flushes, joins; idempotent (the destructor calls it)
  // Drains every tap once (the writer thread does this; also for single-threaded use).
  void drain();

  std::string pathOf(const std::string& bus) const;
  std::uint64_t framesWritten() const { return written_.load(std::memory_order_relaxed); }
  std::uint64_t framesDropped() const;

  // The offset from CLOCK_MONOTONIC to the epoch (CLOCK_REALTIME), now.
  static std::int64_t monotonicToEpochNs();

 private:
  struct Log {
    std::string bus;
    std::unique_ptr<FrameTap> tap;
    std::unique_ptr<CandumpWriter> writer;
  };
  std::string directory_;
  std::int64_t epoch_offset_ns_;
  std::size_t tap_capacity_;
  std::vector<Log> logs_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> written_{0};
};

}  // namespace ius::can
