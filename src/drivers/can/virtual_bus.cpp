#include "drivers/can/virtual_bus.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ius::can {

namespace {
constexpr std::uint32_t kMagic = 0x49564342;  // "IVCB"
constexpr std::uint32_t kLayoutVersion = 1;
constexpr std::uint32_t kReady = 2;

std::int64_t wallNs() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
}

// Arbitration priority: lower wins. Base id first, then SRR/IDE (standard wins), then the
// extended bits, then RTR (data wins).
std::uint64_t arbitrationKey(const Frame& f) {
  const std::uint32_t id = f.id();
  const std::uint64_t rtr = f.isRemote() ? 1 : 0;
  if (!f.isExtended()) return (static_cast<std::uint64_t>(id) << 20) | (rtr << 19);
  return (static_cast<std::uint64_t>(id >> 18) << 20) | (1ull << 19) |
         (static_cast<std::uint64_t>(id & 0x3FFFF) << 1) | rtr;
}

std::string shmName(const std::string& bus) {
  return "/ius_vcan_" + bus;
}
}  // namespace

struct TxEntry {
  Frame frame;
  std::int64_t submit_ns;
};

struct alignas(64) NodeSlot {
  std::atomic<std::int32_t> owner_pid;
  std::atomic<std::uint64_t> head;  // consumed by the arbiter
  std::atomic<std::uint64_t> tail;  // produced by the owner
  TxEntry queue[VirtualBusPort::kTxQueueDepth];
};

struct alignas(64) RingSlot {
  std::atomic<std::uint64_t> seq;  // position + 1 when complete, 0 while being written
  Frame frame;
  std::int64_t end_ns;
  std::int32_t sender;
};

struct VirtualBusSegment {
  std::atomic<std::uint32_t> ready;
  std::uint32_t magic;
  std::uint32_t version;
  std::uint32_t nominal_bitrate;
  std::uint32_t data_bitrate;
  std::uint32_t fd;
  std::atomic<std::uint64_t> arbiter_token;
  std::atomic<std::int64_t> arbiter_since_wall_ns;
  std::atomic<std::int64_t> wire_free_ns;
  std::atomic<std::uint64_t> write_pos;
  std::atomic<std::int64_t> busy_ns;
  std::atomic<std::uint64_t> frames;
  NodeSlot nodes[VirtualBusPort::kMaxNodes];
  RingSlot ring[VirtualBusPort::kRingSize];
};

VirtualBusPort::VirtualBusPort(const std::string& bus_name, const VirtualBusOptions& options)
    : name_(bus_name),
      options_(options),
      clock_(options.clock ? options.clock : &MonotonicClock::instance()) {
  if (bus_name.empty() || bus_name.find('/') != std::string::npos) {
    throw std::runtime_error("virtual CAN bus name '" + bus_name +
                             "' is invalid: expected a non-empty name without '/'");
  }
  if (options_.rates.nominal == 0)
    throw std::runtime_error("virtual CAN bus '" + bus_name + "': bit rate 0");
  const std::string path = shmName(bus_name);
  bool created = true;
  int fd = shm_open(path.c_str(), O_RDWR | O_CREAT | O_EXCL, 0660);
  if (fd < 0 && errno == EEXIST) {
    created = false;
    fd = shm_open(path.c_str(), O_RDWR, 0660);
  }
  if (fd < 0) {
    throw std::runtime_error("virtual CAN bus '" + bus_name + "': shm_open(" + path +
                             ") failed: " + std::strerror(errno));
  }
  const auto size = static_cast<off_t>(sizeof(VirtualBusSegment));
  if (created && ftruncate(fd, size) != 0) {
    const int err = errno;
    close(fd);
    throw std::runtime_error("virtual CAN bus '" + bus_name +
                             "': ftruncate failed: " + std::strerror(err));
  }
  if (!created) {
    // The creator may still be sizing the segment.
    for (int i = 0; i < 1000; ++i) {
      struct stat st {};
      if (fstat(fd, &st) == 0 && st.st_size >= size) break;
      usleep(1000);
    }
  }
  void* mem = mmap(nullptr, sizeof(VirtualBusSegment), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  close(fd);
  if (mem == MAP_FAILED) {
    throw std::runtime_error("virtual CAN bus '" + bus_name +
                             "': mmap failed: " + std::strerror(errno));
  }
  segment_ = static_cast<VirtualBusSegment*>(mem);
  auto& seg = *segment_;
  if (created) {
    // ftruncate gave zeroed memory: atomics start at 0.
    seg.magic = kMagic;
    seg.version = kLayoutVersion;
    seg.nominal_bitrate = options_.rates.nominal;
    seg.data_bitrate = options_.rates.data;
    seg.fd = options_.fd ? 1 : 0;
    seg.ready.store(kReady, std::memory_order_release);
  } else {
    for (int i = 0; i < 1000 && seg.ready.load(std::memory_order_acquire) != kReady; ++i)
      usleep(1000);
    std::string problem;
    if (seg.ready.load(std::memory_order_acquire) != kReady)
      problem = "the creator never finished initialising it";
    else if (seg.magic != kMagic || seg.version != kLayoutVersion)
      problem = "layout version differs";
    else if (seg.nominal_bitrate != options_.rates.nominal)
      problem = "bitrate " + std::to_string(options_.rates.nominal) + " but the bus runs at " +
                std::to_string(seg.nominal_bitrate);
    else if (seg.data_bitrate != options_.rates.data)
      problem = "data_bitrate " + std::to_string(options_.rates.data) + " but the bus runs at " +
                std::to_string(seg.data_bitrate);
    else if ((seg.fd != 0) != options_.fd)
      problem = std::string("fd ") + (options_.fd ? "true" : "false") + " but the bus has fd " +
                (seg.fd ? "true" : "false");
    if (!problem.empty()) {
      munmap(segment_, sizeof(VirtualBusSegment));
      segment_ = nullptr;
      throw std::runtime_error("virtual CAN bus '" + bus_name + "': " + problem);
    }
  }
  const std::int32_t pid = getpid();
  for (int i = 0; i < kMaxNodes && node_ < 0; ++i) {
    std::int32_t expected = 0;
    auto& slot = seg.nodes[i];
    std::int32_t owner = slot.owner_pid.load();
    if (owner != 0 && kill(owner, 0) != 0 && errno == ESRCH) {
      // A crashed process left its slot: take it over.
      expected = owner;
    }
    if (slot.owner_pid.compare_exchange_strong(expected, pid)) {
      slot.head.store(slot.tail.load());
      node_ = i;
    }
  }
  if (node_ < 0) {
    munmap(segment_, sizeof(VirtualBusSegment));
    segment_ = nullptr;
    throw std::runtime_error("virtual CAN bus '" + bus_name + "': all " +
                             std::to_string(kMaxNodes) + " node slots are in use");
  }
  token_ = (static_cast<std::uint64_t>(pid) << 8) | static_cast<std::uint64_t>(node_ + 1);
  read_pos_ = seg.write_pos.load(std::memory_order_acquire);
}

VirtualBusPort::~VirtualBusPort() {
  if (!segment_) return;
  auto& seg = *segment_;
  std::uint64_t mine = token_;
  seg.arbiter_token.compare_exchange_strong(mine, 0);
  seg.nodes[node_].owner_pid.store(0, std::memory_order_release);
  munmap(segment_, sizeof(VirtualBusSegment));
}

std::string VirtualBusPort::shmObjectName(const std::string& bus_name) {
  return shmName(bus_name);
}

void VirtualBusPort::unlink(const std::string& bus_name) {
  shm_unlink(shmName(bus_name).c_str());
}

SendStatus VirtualBusPort::send(const Frame& frame) {
  if (!isTransmittable(frame) || (frame.fd && !options_.fd)) return SendStatus::kInvalidFrame;
  auto& slot = segment_->nodes[node_];
  const std::uint64_t tail = slot.tail.load(std::memory_order_relaxed);
  const std::uint64_t head = slot.head.load(std::memory_order_acquire);
  if (tail - head >= static_cast<std::uint64_t>(kTxQueueDepth)) {
    counters_.add(counters_.tx_queue_full);
    pump();
    return SendStatus::kQueueFull;
  }
  TxEntry& entry = slot.queue[tail % kTxQueueDepth];
  entry.frame = frame;
  entry.submit_ns = clock_->nowNs();
  slot.tail.store(tail + 1, std::memory_order_release);
  counters_.add(counters_.tx_frames);
  pump();
  return SendStatus::kOk;
}

void VirtualBusPort::pump() {
  arbitrate(clock_->nowNs());
}

void VirtualBusPort::arbitrate(std::int64_t now) {
  auto& seg = *segment_;
  std::uint64_t free_token = 0;
  if (!seg.arbiter_token.compare_exchange_strong(free_token, token_, std::memory_order_acquire)) {
    // Someone else arbitrates. If that someone died holding it, take it over (checked rarely).
    const std::int64_t since = seg.arbiter_since_wall_ns.load(std::memory_order_relaxed);
    const std::int64_t wall = wallNs();
    if (wall - since < 200 * kNsPerMs) return;
    const auto holder_pid = static_cast<pid_t>(free_token >> 8);
    if (holder_pid == getpid() || kill(holder_pid, 0) == 0 || errno != ESRCH) return;
    if (!seg.arbiter_token.compare_exchange_strong(free_token, token_, std::memory_order_acquire))
      return;
  }
  seg.arbiter_since_wall_ns.store(wallNs(), std::memory_order_relaxed);
  const BitRates rates{seg.nominal_bitrate, seg.data_bitrate};
  for (int round = 0; round < 256; ++round) {
    const std::int64_t wire_free = seg.wire_free_ns.load(std::memory_order_relaxed);
    // The arbitration instant: when the wire is free and at least one frame is pending.
    std::int64_t earliest = INT64_MAX;
    for (auto& node : seg.nodes) {
      const std::uint64_t head = node.head.load(std::memory_order_relaxed);
      if (head == node.tail.load(std::memory_order_acquire)) continue;
      earliest = std::min(earliest, node.queue[head % kTxQueueDepth].submit_ns);
    }
    if (earliest == INT64_MAX) break;
    const std::int64_t start = std::max(wire_free, earliest);
    if (start > now) break;
    int winner = -1;
    std::uint64_t best = UINT64_MAX;
    for (int i = 0; i < kMaxNodes; ++i) {
      auto& node = seg.nodes[i];
      const std::uint64_t head = node.head.load(std::memory_order_relaxed);
      if (head == node.tail.load(std::memory_order_acquire)) continue;
      const TxEntry& e = node.queue[head % kTxQueueDepth];
      if (e.submit_ns > start) continue;
      const std::uint64_t key = arbitrationKey(e.frame);
      if (key < best) {
        best = key;
        winner = i;
      }
    }
    auto& node = seg.nodes[winner];
    const std::uint64_t head = node.head.load(std::memory_order_relaxed);
    const TxEntry& entry = node.queue[head % kTxQueueDepth];
    const std::int64_t duration = exactFrameBits(entry.frame).durationNs(rates);
    const std::uint64_t pos = seg.write_pos.load(std::memory_order_relaxed);
    RingSlot& slot = seg.ring[pos % kRingSize];
    slot.seq.store(0, std::memory_order_relaxed);
    std::atomic_thread_fence(std::memory_order_release);
    slot.frame = entry.frame;
    slot.frame.timestamp_ns = start + duration;
    slot.end_ns = start + duration;
    slot.sender = winner;
    slot.seq.store(pos + 1, std::memory_order_release);
    seg.write_pos.store(pos + 1, std::memory_order_release);
    node.head.store(head + 1, std::memory_order_release);
    seg.wire_free_ns.store(start + duration, std::memory_order_relaxed);
    seg.busy_ns.fetch_add(duration, std::memory_order_relaxed);
    seg.frames.fetch_add(1, std::memory_order_relaxed);
  }
  seg.arbiter_token.store(0, std::memory_order_release);
}

bool VirtualBusPort::receive(Frame& frame) {
  const std::int64_t now = clock_->nowNs();
  arbitrate(now);
  auto& seg = *segment_;
  while (true) {
    const std::uint64_t written = seg.write_pos.load(std::memory_order_acquire);
    if (read_pos_ >= written) return false;
    if (written - read_pos_ > static_cast<std::uint64_t>(kRingSize)) {
      // We were lapped: the oldest frames are gone.
      const std::uint64_t lost = written - read_pos_ - kRingSize;
      counters_.add(counters_.rx_overflow, lost);
      read_pos_ = written - kRingSize;
    }
    const RingSlot& slot = seg.ring[read_pos_ % kRingSize];
    const std::uint64_t seq1 = slot.seq.load(std::memory_order_acquire);
    if (seq1 != read_pos_ + 1) {
      if (seq1 > read_pos_ + 1 || seq1 == 0) {
        // Overwritten under us (or being overwritten): skip it as lost.
        if (seq1 == 0 && written - read_pos_ < static_cast<std::uint64_t>(kRingSize)) return false;
        counters_.add(counters_.rx_overflow);
        ++read_pos_;
        continue;
      }
      return false;
    }
    Frame copy = slot.frame;
    const std::int64_t end = slot.end_ns;
    const std::int32_t sender = slot.sender;
    std::atomic_thread_fence(std::memory_order_acquire);
    if (slot.seq.load(std::memory_order_relaxed) != seq1) continue;  // torn: re-read
    if (end > now) return false;                                     // still on the wire
    ++read_pos_;
    if (sender == node_ && !options_.receive_own) continue;
    if (copy.fd && !options_.fd) continue;
    frame = copy;
    counters_.add(counters_.rx_frames);
    return true;
  }
}

std::int64_t VirtualBusPort::busyNs() const {
  return segment_->busy_ns.load(std::memory_order_relaxed);
}
std::uint64_t VirtualBusPort::framesOnWire() const {
  return segment_->frames.load(std::memory_order_relaxed);
}

BusLoadMeter::BusLoadMeter(const VirtualBusPort& port)
    : port_(port), start_time_(port.nowNs()), start_busy_(port.busyNs()) {}

double BusLoadMeter::sample() {
  const std::int64_t now = port_.nowNs();
  const std::int64_t busy = port_.busyNs();
  const double load = now > start_time_ ? static_cast<double>(busy - start_busy_) /
                                              static_cast<double>(now - start_time_)
                                        : 0.0;
  start_time_ = now;
  start_busy_ = busy;
  return load;
}

}  // namespace ius::can
