// Fuzz target: the ATI Net F/T CAN decoder (ft/ati_netft_can.hpp onFrame) with the sim board's
// sensor configuration. Input: frames (fuzz::readFrame), each offered at the next millisecond,
// with a sample request, a staleness update and every 7th frame a tare in between.
// Oracle: no crash or UB; frames that are not the sensor's are declined; a valid reading is
// finite and its counts convert with the board's factors.
#include <cmath>
#include <cstdlib>

#include "board/board.hpp"
#include "drivers/ft/ati_netft_can.hpp"
#include "drivers/ft/ati_netft_protocol.hpp"
#include "fuzz_support.hpp"

using namespace ius;

namespace {

const ft::FtDriverConfig& simConfig() {
  static const ft::FtDriverConfig config = [] {
    const board::Board board = board::loadBoard(IUS_BOARDS_DIR "/sim");
    if (!board.ft) std::abort();
    ft::FtDriverConfig made;
    made.base_id = board.ft->base_id;
    made.counts_per_force = board.ft->counts_per_force;
    made.counts_per_torque = board.ft->counts_per_torque;
    made.force_range_n = board.ft->force_range_n;
    made.torque_range_nm = board.ft->torque_range_nm;
    return made;
  }();
  return config;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const ft::FtDriverConfig& config = simConfig();
  fuzz::QueuePort port(false);
  ft::AtiNetFtCanDriver driver(port, config);
  fuzz::ByteReader in(data, size);
  std::int64_t now = 0;
  for (int n = 1; !in.empty(); ++n) {
    const can::Frame frame = fuzz::readFrame(in);
    const bool ours = driver.onFrame(frame, now);
    const bool could_be_ours = !frame.isError() && !frame.isExtended() && !frame.isRemote() &&
                               (frame.id() == config.base_id + ft::kReplyForceTorqueOffset ||
                                frame.id() == config.base_id + ft::kReplyStatusOffset);
    if (ours != could_be_ours) std::abort();
    driver.requestSample(now);
    now += 1'000'000;
    driver.updateStale(now);
    if (n % 7 == 0) driver.tare();
    const ft::FtReading& reading = driver.reading();
    if (reading.valid) {
      for (int i = 0; i < 6; ++i) {
        const double per = i < 3 ? config.counts_per_force : config.counts_per_torque;
        if (!std::isfinite(reading.wrench[i]) || reading.untared[i] != reading.counts[i] / per) {
          std::abort();
        }
      }
    }
  }
  return 0;
}
