#include "drivers/canopen/pdo_layout.hpp"

#include "drivers/canopen/canopen_ids.hpp"

namespace ius::canopen {

ConfigSequence configurationWrites(std::uint8_t node, std::uint16_t heartbeat_ms) {
  ConfigSequence seq;
  auto add = [&](std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint8_t size) {
    seq.writes[seq.count++] = SdoWrite{index, sub, value, size};
  };
  // Each PDO (CiA 301 7.5.2.36): disable, clear the mapping, write entries, set the count,
  // synchronous, enable.
  auto pdo = [&](std::uint16_t comm, std::uint16_t map, std::uint32_t cob,
                 const std::uint32_t* entries, int n) {
    add(comm, 1, cob | kPdoDisabledBit, 4);
    add(map, 0, 0, 1);
    for (int i = 0; i < n; ++i) add(map, static_cast<std::uint8_t>(i + 1), entries[i], 4);
    add(map, 0, static_cast<std::uint32_t>(n), 1);
    add(comm, 2, 1, 1);  // transmission type 1: synchronous, every SYNC
    add(comm, 1, cob, 4);
  };
  const std::uint32_t rpdo1[] = {mapEntry(kControlword, 0, 16), mapEntry(kTargetTorque, 0, 16)};
  const std::uint32_t tpdo1[] = {mapEntry(kStatusword, 0, 16), mapEntry(kPositionActual, 0, 32),
                                 mapEntry(kTorqueActual, 0, 16)};
  const std::uint32_t tpdo2[] = {mapEntry(kVelocityActual, 0, 32)};
  pdo(kRpdoComm, kRpdoMap, kRpdoBase[0] + node, rpdo1, 2);
  pdo(kTpdoComm, kTpdoMap, (kTpdoBase[0] + node) | kPdoNoRtrBit, tpdo1, 3);
  pdo(kTpdoComm + 1, kTpdoMap + 1, (kTpdoBase[1] + node) | kPdoNoRtrBit, tpdo2, 1);
  add(kModesOfOperation, 0, static_cast<std::uint8_t>(kModeCst), 1);
  add(kProducerHeartbeat, 0, heartbeat_ms, 2);
  return seq;
}

can::Frame packRpdo1(std::uint8_t node, const DriveCommand& command) {
  std::uint8_t b[kRpdo1Bytes];
  can::putU16(b, command.controlword);
  can::putU16(b + 2, static_cast<std::uint16_t>(command.target_torque));
  return can::makeFrame(kRpdoBase[0] + node, b);
}

bool unpackTpdo1(const can::Frame& frame, DriveSample& sample) {
  if (frame.fd || frame.size() != kTpdo1Bytes) return false;
  const std::uint8_t* d = frame.data();
  sample.statusword = can::getU16(d);
  sample.position = can::getI32(d + 2);
  sample.torque = can::getI16(d + 6);
  return true;
}

bool unpackTpdo2(const can::Frame& frame, DriveSample& sample) {
  if (frame.fd || frame.size() != kTpdo2Bytes) return false;
  sample.velocity = can::getI32(frame.data());
  return true;
}

}  // namespace ius::canopen
