#pragma once
// The robot-state channel: the RT thread publishes one timestamped sample per cycle into a
// seqlock in POSIX shared memory; perception (another process) reads the newest one.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "ipc/seqlock.hpp"
#include "ipc/shared_memory.hpp"

namespace ius::ipc {

struct RobotStateSample {
  std::uint64_t cycle = 0;               // control cycle counter
  std::int64_t monotonic_ns = 0;         // CLOCK_MONOTONIC at the cycle's wake-up
  std::uint32_t mode = 0;                // the controller's mode (controller::ControlMode)
  std::uint32_t flags = 0;               // kInContact, kSafetyStop, ...
  std::array<double, 7> q{};             // rad
  std::array<double, 7> qdot{};          // rad/s
  std::array<double, 7> tau_measured{};  // Nm, joint side
  std::array<double, 7> tau_command{};   // Nm, joint side
  std::array<double, 6> wrench{};        // F/T sensor frame: N, Nm
  std::array<double, 3> tcp_position{};  // probe_tcp in the base frame, m
  std::array<double, 4> tcp_orientation{1.0, 0.0, 0.0, 0.0};  // quaternion w, x, y, z

  static constexpr std::uint32_t kInContact = 1u << 0;
  static constexpr std::uint32_t kSafetyStop = 1u << 1;
};

inline constexpr std::uint64_t kRobotStateMagic = 0x3154415453535549ULL;  // "IUSSTAT1" in memory
inline constexpr std::uint32_t kRobotStateVersion = 1;

struct RobotStateLayout {
  std::uint64_t magic;
  std::uint32_t version;
  std::uint32_t sample_size;
  SeqLock<RobotStateSample> lock;
};

// Owned by ius-control: creates the region and publishes from the RT thread.
class RobotStateWriter {
 public:
  explicit RobotStateWriter(const std::string& shm_name);
  // RT: wait-free, no allocation.
  void publish(const RobotStateSample& sample) noexcept { layout_->lock.write(sample); }

 private:
  SharedMemoryRegion region_;
  RobotStateLayout* layout_;
};

// Used by perception: opens an existing region; throws IpcError if the region's magic, version
// or sample size differ from this build's (naming the field and both values).
class RobotStateReader {
 public:
  explicit RobotStateReader(const std::string& shm_name);
  // The newest sample, or nullopt if nothing was published yet or the writer kept overlapping.
  std::optional<RobotStateSample> latest() const noexcept;

 private:
  SharedMemoryRegion region_;
  const RobotStateLayout* layout_;
};

}  // namespace ius::ipc
