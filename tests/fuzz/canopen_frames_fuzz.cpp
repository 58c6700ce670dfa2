// Fuzz target: the CANopen frame decoders on arbitrary frames: the expedited SDO client
// (canopen/sdo.hpp) in the middle of a download or an upload, the PDO unpacking of the classic CiA
// 301 layout (pdo_layout.hpp) and the CiA 402 statusword decoding and state machine (cia402.hpp).
// Input: byte 0 selects the transfer (bit 0 upload, bits 1-7 node id), then frames (see
// fuzz::readFrame). Oracle: no crash or UB; a decode that fails leaves the sample untouched; the
// SDO client ends in a defined status.
#include <cstdlib>
#include <cstring>

#include "drivers/canopen/cia402.hpp"
#include "drivers/canopen/pdo_layout.hpp"
#include "drivers/canopen/sdo.hpp"
#include "fuzz_support.hpp"

using namespace ius;
using namespace ius::canopen;

namespace {

bool sameSample(const DriveSample& a, const DriveSample& b) {
  return a.statusword == b.statusword && a.position == b.position && a.velocity == b.velocity &&
         a.torque == b.torque;
}

void decodePdos(const can::Frame& frame) {
  {
    DriveSample sample{0x1234, 5, 6, 7};
    const DriveSample before = sample;
    if (!unpackTpdo1(frame, sample) && !sameSample(sample, before)) std::abort();
  }
  DriveSample sample{0x1234, 5, 6, 7};
  const DriveSample before = sample;
  if (!unpackTpdo2(frame, sample) && !sameSample(sample, before)) std::abort();
  const DriveState state = decodeStatusword(sample.statusword);
  (void)driveStateName(state);
  std::uint16_t controlword = 0;
  for (const DriveGoal goal :
       {DriveGoal::kDisabled, DriveGoal::kOperationEnabled, DriveGoal::kQuickStop}) {
    controlword = nextControlword(state, goal, (sample.statusword & 1u) != 0, controlword);
  }
  if (frame.size() >= 2) {
    const std::uint16_t received = can::getU16(frame.data());
    const DriveState next = applyControlword(state, received, controlword);
    if (decodeStatusword(statuswordFor(next)) != next && next != DriveState::kUnknown) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::ByteReader in(data, size);
  const std::uint8_t select = in.u8();
  const bool upload = (select & 1u) != 0;
  const auto node = static_cast<std::uint8_t>(1 + (select >> 1) % 127);
  SdoClient client(node, 50'000'000);
  std::int64_t now = 0;
  if (upload) {
    (void)client.startUpload(kRatedTorque, 0, now);
  } else {
    (void)client.startDownload(kProducerHeartbeat, 0, 10, 2, now);
  }
  while (!in.empty()) {
    const can::Frame frame = fuzz::readFrame(in);
    (void)client.onFrame(frame);
    now += 1'000'000;
    const SdoStatus status = client.poll(now);
    can::Frame abort_frame;
    if (client.takePendingAbort(abort_frame) && !can::isTransmittable(abort_frame)) std::abort();
    if (status != SdoStatus::kBusy) {
      (void)client.abortCode();
      (void)client.uploadedValue();
      if (client.uploadedSize() > 4) std::abort();
      if (upload) {
        (void)client.startUpload(kRatedTorque, 0, now);
      } else {
        (void)client.startDownload(kProducerHeartbeat, 0, 10, 2, now);
      }
    }
    decodePdos(frame);
  }
  return 0;
}
