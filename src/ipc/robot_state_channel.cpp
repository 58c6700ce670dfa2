#include "ipc/robot_state_channel.hpp"

#include <new>

namespace ius::ipc {

RobotStateWriter::RobotStateWriter(const std::string& shm_name)
    : region_(SharedMemoryRegion::create(shm_name, sizeof(RobotStateLayout))),
      layout_(new (region_.data()) RobotStateLayout{}) {
  layout_->version = kRobotStateVersion;
  layout_->sample_size = sizeof(RobotStateSample);
  // The magic goes last: a reader that sees it sees an initialised layout.
  std::atomic_thread_fence(std::memory_order_release);
  layout_->magic = kRobotStateMagic;
}

RobotStateReader::RobotStateReader(const std::string& shm_name)
    : region_(SharedMemoryRegion::open(shm_name)),
      layout_(static_cast<const RobotStateLayout*>(region_.data())) {
  const std::string where = "robot state channel '" + shm_name + "': ";
  if (region_.size() < sizeof(RobotStateLayout)) {
    throw IpcError(where + "region size " + std::to_string(region_.size()) + " < expected " +
                   std::to_string(sizeof(RobotStateLayout)));
  }
  if (layout_->magic != kRobotStateMagic) {
    throw IpcError(where + "magic = " + std::to_string(layout_->magic) + ", expected " +
                   std::to_string(kRobotStateMagic));
  }
  if (layout_->version != kRobotStateVersion) {
    throw IpcError(where + "version = " + std::to_string(layout_->version) + ", expected " +
                   std::to_string(kRobotStateVersion));
  }
  if (layout_->sample_size != sizeof(RobotStateSample)) {
    throw IpcError(where + "sample_size = " + std::to_string(layout_->sample_size) + ", expected " +
                   std::to_string(sizeof(RobotStateSample)));
  }
}

std::optional<RobotStateSample> RobotStateReader::latest() const noexcept {
  if (layout_->lock.writeCount() == 0) return std::nullopt;
  RobotStateSample sample;
  if (!layout_->lock.read(sample)) return std::nullopt;
  return sample;
}

}  // namespace ius::ipc
