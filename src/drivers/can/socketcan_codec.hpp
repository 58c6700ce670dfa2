#pragma once
// The parts of the SocketCAN backend that do not need a CAN socket: turning the bytes of a
// read() into a Frame (16 bytes = can_frame, 72 = canfd_frame), the bytes to write() for a
// Frame, the receive control messages (SO_TIMESTAMP, SO_RXQ_OVFL) and error-frame decoding.
// These are what the unit tests exercise on machines without AF_CAN.
#include <linux/can/error.h>
#include <sys/socket.h>

#include <cstddef>
#include <cstdint>
#include <optional>

#include "drivers/can/can_frame.hpp"

namespace ius::can {

// Decodes one read(); nullopt for a size that is neither CAN_MTU nor CANFD_MTU.
std::optional<Frame> decodeSocketCanRead(const void* buffer, std::size_t bytes);
// Fills `buffer` (at least CANFD_MTU bytes) and returns how many bytes to write().
std::size_t encodeSocketCanWrite(const Frame& frame, void* buffer);

struct ReceiveMeta {
  bool has_timestamp = false;
  std::int64_t timestamp_ns = 0;
  bool has_drop_count = false;
  std::uint32_t drop_count = 0;  // SO_RXQ_OVFL: total frames dropped by the socket so far
};
// Reads SCM_TIMESTAMP / SCM_TIMESTAMPNS and SO_RXQ_OVFL from a received msghdr.
ReceiveMeta parseReceiveControl(const msghdr& message);

enum class ControllerProblem : std::uint8_t {
  kNone = 0,
  kRxOverflow = CAN_ERR_CRTL_RX_OVERFLOW,
  kTxOverflow = CAN_ERR_CRTL_TX_OVERFLOW,
  kRxWarning = CAN_ERR_CRTL_RX_WARNING,
  kTxWarning = CAN_ERR_CRTL_TX_WARNING,
  kRxPassive = CAN_ERR_CRTL_RX_PASSIVE,
  kTxPassive = CAN_ERR_CRTL_TX_PASSIVE,
  kActive = CAN_ERR_CRTL_ACTIVE,
};

struct ErrorFrameInfo {
  bool bus_off = false;
  bool restarted = false;  // CAN_ERR_RESTARTED: the controller recovered
  bool no_ack = false;     // CAN_ERR_ACK: nobody acknowledged (alone on the bus)
  bool tx_timeout = false;
  bool lost_arbitration = false;
  bool protocol_violation = false;
  bool transceiver = false;
  bool bus_error = false;
  std::uint8_t controller = 0;      // CAN_ERR_CRTL_* bits from data[1]
  bool error_warning = false;       // any RX/TX warning bit
  bool error_passive = false;       // any RX/TX passive bit
  std::uint8_t tx_error_count = 0;  // data[6]/data[7] when CAN_ERR_CNT is set
  std::uint8_t rx_error_count = 0;
  bool has_counters = false;
};
// Decodes an error frame (Frame::isError()); a non-error frame decodes to all-false.
ErrorFrameInfo decodeErrorFrame(const Frame& frame);

}  // namespace ius::can
