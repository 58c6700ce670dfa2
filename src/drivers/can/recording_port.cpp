#include "drivers/can/recording_port.hpp"

#include <time.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>

namespace ius::can {

namespace {
std::size_t roundUpPowerOfTwo(std::size_t n) {
  std::size_t p = 1;
  while (p < n) p <<= 1;
  return p;
}
}  // namespace

FrameTap::FrameTap(std::size_t capacity)
    : slots_(roundUpPowerOfTwo(capacity < 2 ? 2 : capacity)), mask_(slots_.size() - 1) {}

bool FrameTap::push(const Frame& frame) noexcept {
  const std::size_t head = head_.load(std::memory_order_relaxed);
  if (head - tail_.load(std::memory_order_acquire) >= slots_.size()) {
    dropped_.store(dropped_.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    return false;
  }
  slots_[head & mask_] = frame;
  head_.store(head + 1, std::memory_order_release);
  return true;
}

bool FrameTap::pop(Frame& frame) noexcept {
  const std::size_t tail = tail_.load(std::memory_order_relaxed);
  if (tail == head_.load(std::memory_order_acquire)) return false;
  frame = slots_[tail & mask_];
  tail_.store(tail + 1, std::memory_order_release);
  return true;
}

RecordingPort::RecordingPort(Port& inner, FrameTap& tap, const Clock& clock)
    : inner_(inner), tap_(tap), clock_(clock) {}

SendStatus RecordingPort::send(const Frame& frame) {
  const SendStatus status = inner_.send(frame);
  if (status == SendStatus::kOk) {
    Frame stamped = frame;
    stamped.timestamp_ns = clock_.nowNs();  // queued now; on the wire a little later
    tap_.push(stamped);
  }
  return status;
}

bool RecordingPort::receive(Frame& frame) {
  if (!inner_.receive(frame)) return false;
  if (frame.timestamp_ns == 0) {
    Frame stamped = frame;
    stamped.timestamp_ns = clock_.nowNs();
    tap_.push(stamped);
  } else {
    tap_.push(frame);
  }
  return true;
}

CandumpRecorder::CandumpRecorder(std::string directory, std::int64_t epoch_offset_ns,
                                 std::size_t tap_capacity)
    : directory_(std::move(directory)),
      epoch_offset_ns_(epoch_offset_ns),
      tap_capacity_(tap_capacity) {
  std::error_code error;
  std::filesystem::create_directories(directory_, error);
  if (error || !std::filesystem::is_directory(directory_)) {
    throw std::runtime_error("--candump '" + directory_ + "': cannot create the directory" +
                             (error ? ": " + error.message() : ""));
  }
}

CandumpRecorder::~CandumpRecorder() {
  stop();
}

std::string CandumpRecorder::pathOf(const std::string& bus) const {
  return (std::filesystem::path(directory_) / (bus + ".log")).string();
}

FrameTap& CandumpRecorder::addBus(const std::string& bus) {
  if (running_.load()) throw std::runtime_error("candump recorder: addBus after start");
  Log log;
  log.bus = bus;
  log.writer = std::make_unique<CandumpWriter>(pathOf(bus));
  log.tap = std::make_unique<FrameTap>(tap_capacity_);
  logs_.push_back(std::move(log));
  return *logs_.back().tap;
}

void CandumpRecorder::drain() {
  Frame frame;
  for (Log& log : logs_) {
    std::uint64_t n = 0;
    while (log.tap->pop(frame)) {
      frame.timestamp_ns += epoch_offset_ns_;
      log.writer->write(frame, log.bus);
      ++n;
    }
    if (n > 0) {
      log.writer->flush();
      written_.fetch_add(n, std::memory_order_relaxed);
    }
  }
}

void CandumpRecorder::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] {
    while (running_.load(std::memory_order_acquire)) {
      drain();
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
}

void CandumpRecorder::stop() {
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
  drain();
}

std::uint64_t CandumpRecorder::framesDropped() const {
  std::uint64_t n = 0;
  for (const Log& log : logs_) n += log.tap->dropped();
  return n;
}

std::int64_t CandumpRecorder::monotonicToEpochNs() {
  timespec mono{}, real{};
  clock_gettime(CLOCK_MONOTONIC, &mono);
  clock_gettime(CLOCK_REALTIME, &real);
  const auto ns = [](const timespec& t) {
    return static_cast<std::int64_t>(t.tv_sec) * 1000000000LL + t.tv_nsec;
  };
  return ns(real) - ns(mono);
}

}  // namespace ius::can
