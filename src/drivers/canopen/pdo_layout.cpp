#include "drivers/canopen/pdo_layout.hpp"

#include "drivers/canopen/canopen_ids.hpp"

namespace ius::canopen {

PdoLayout pdoLayout(bool fd) {
  PdoLayout layout;
  layout.fd = fd;
  layout.tpdo1_bytes = fd ? 12 : 8;
  layout.tpdo2_bytes = fd ? 0 : 4;
  return layout;
}

ConfigSequence configurationWrites(std::uint8_t node, bool fd, std::uint16_t heartbeat_ms) {
  ConfigSequence seq;
  auto add = [&](std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size) {
    seq.writes[seq.count++] = SdoWrite{index, sub, value, size};
  };
  // Each PDO: disable, clear the mapping, write entries, set the count, synchronous, enable.
  auto pdo = [&](std::uint16_t comm, std::uint16_t map, std::uint32_t cob,
                 const std::uint32_t* entries, int n) {
    add(comm, 1, cob | kPdoDisabledBit, 4);
    if (n == 0) return;  // stays disabled
    add(map, 0, 0, 1);
    for (int i = 0; i < n; ++i) add(map, static_cast<std::uint8_t>(i + 1), entries[i], 4);
    add(map, 0, static_cast<std::uint32_t>(n), 1);
    add(comm, 2, 1, 1);  // transmission type 1: synchronous, every SYNC
    add(comm, 1, cob, 4);
  };
  const std::uint32_t rpdo1[] = {mapEntry(kControlword, 0, 16), mapEntry(kTargetTorque, 0, 16)};
  const std::uint32_t tpdo1_classic[] = {mapEntry(kStatusword, 0, 16),
                                         mapEntry(kPositionActual, 0, 32),
                                         mapEntry(kTorqueActual, 0, 16)};
  const std::uint32_t tpdo1_fd[] = {mapEntry(kStatusword, 0, 16), mapEntry(kPositionActual, 0, 32),
                                    mapEntry(kVelocityActual, 0, 32),
                                    mapEntry(kTorqueActual, 0, 16)};
  const std::uint32_t tpdo2[] = {mapEntry(kVelocityActual, 0, 32)};
  pdo(kRpdoComm, kRpdoMap, kRpdoBase[0] + node, rpdo1, 2);
  if (fd) {
    pdo(kTpdoComm, kTpdoMap, kTpdoBase[0] + node, tpdo1_fd, 4);
    pdo(kTpdoComm + 1, kTpdoMap + 1, kTpdoBase[1] + node, nullptr, 0);
  } else {
    pdo(kTpdoComm, kTpdoMap, kTpdoBase[0] + node, tpdo1_classic, 3);
    pdo(kTpdoComm + 1, kTpdoMap + 1, kTpdoBase[1] + node, tpdo2, 1);
  }
  add(kModesOfOperation, 0, static_cast<std::uint8_t>(kModeCst), 1);
  add(kProducerHeartbeat, 0, heartbeat_ms, 2);
  return seq;
}

can::Frame packRpdo1(std::uint8_t node, const DriveCommand& command, bool fd) {
  std::uint8_t b[4];
  can::putU16(b, command.controlword);
  can::putU16(b + 2, static_cast<std::uint16_t>(command.target_torque));
  return fd ? can::makeFdFrame(kRpdoBase[0] + node, b) : can::makeFrame(kRpdoBase[0] + node, b);
}

bool unpackTpdo1(const can::Frame& frame, bool fd, DriveSample& sample) {
  const std::uint8_t* d = frame.data();
  if (fd) {
    if (frame.size() != 12) return false;
    sample.statusword = can::getU16(d);
    sample.position = can::getI32(d + 2);
    sample.velocity = can::getI32(d + 6);
    sample.torque = can::getI16(d + 10);
    return true;
  }
  if (frame.size() != 8) return false;
  sample.statusword = can::getU16(d);
  sample.position = can::getI32(d + 2);
  sample.torque = can::getI16(d + 6);
  return true;
}

bool unpackTpdo2(const can::Frame& frame, DriveSample& sample) {
  if (frame.size() != 4) return false;
  sample.velocity = can::getI32(frame.data());
  return true;
}

}  // namespace ius::canopen
