#include "drivers/can/socketcan_codec.hpp"

#include <sys/time.h>

#include <cstring>

namespace ius::can {

std::optional<Frame> decodeSocketCanRead(const void* buffer, std::size_t bytes) {
  Frame frame;
  if (bytes == CAN_MTU) {
    can_frame cf;
    std::memcpy(&cf, buffer, sizeof cf);
    if (cf.len > CAN_MAX_DLEN) return std::nullopt;
    return fromCanFrame(cf);
  }
  if (bytes == CANFD_MTU) {
    std::memcpy(&frame.raw, buffer, sizeof frame.raw);
    if (frame.raw.len > CANFD_MAX_DLEN) return std::nullopt;
    frame.fd = true;
    return frame;
  }
  return std::nullopt;
}

std::size_t encodeSocketCanWrite(const Frame& frame, void* buffer) {
  if (frame.fd) {
    std::memcpy(buffer, &frame.raw, CANFD_MTU);
    return CANFD_MTU;
  }
  const can_frame cf = toCanFrame(frame);
  std::memcpy(buffer, &cf, CAN_MTU);
  return CAN_MTU;
}

ReceiveMeta parseReceiveControl(const msghdr& message) {
  ReceiveMeta meta;
  for (cmsghdr* c = CMSG_FIRSTHDR(const_cast<msghdr*>(&message)); c != nullptr;
       c = CMSG_NXTHDR(const_cast<msghdr*>(&message), c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SCM_TIMESTAMP && c->cmsg_len >= CMSG_LEN(sizeof(timeval))) {
      timeval tv;
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      meta.has_timestamp = true;
      meta.timestamp_ns = static_cast<std::int64_t>(tv.tv_sec) * 1000000000 + tv.tv_usec * 1000;
    } else if (c->cmsg_type == SCM_TIMESTAMPNS && c->cmsg_len >= CMSG_LEN(sizeof(timespec))) {
      timespec ts;
      std::memcpy(&ts, CMSG_DATA(c), sizeof ts);
      meta.has_timestamp = true;
      meta.timestamp_ns = static_cast<std::int64_t>(ts.tv_sec) * 1000000000 + ts.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL && c->cmsg_len >= CMSG_LEN(sizeof(std::uint32_t))) {
      std::memcpy(&meta.drop_count, CMSG_DATA(c), sizeof meta.drop_count);
      meta.has_drop_count = true;
    }
  }
  return meta;
}

ErrorFrameInfo decodeErrorFrame(const Frame& frame) {
  ErrorFrameInfo info;
  if (!frame.isError()) return info;
  const std::uint32_t cls = frame.raw.can_id & CAN_ERR_MASK;
  const std::uint8_t* d = frame.raw.data;
  info.bus_off = (cls & CAN_ERR_BUSOFF) != 0;
  info.restarted = (cls & CAN_ERR_RESTARTED) != 0;
  info.no_ack = (cls & CAN_ERR_ACK) != 0;
  info.tx_timeout = (cls & CAN_ERR_TX_TIMEOUT) != 0;
  info.lost_arbitration = (cls & CAN_ERR_LOSTARB) != 0;
  info.protocol_violation = (cls & CAN_ERR_PROT) != 0;
  info.transceiver = (cls & CAN_ERR_TRX) != 0;
  info.bus_error = (cls & CAN_ERR_BUSERROR) != 0;
  if (cls & CAN_ERR_CRTL) {
    info.controller = d[1];
    info.error_warning = (d[1] & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    info.error_passive = (d[1] & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
  }
#ifdef CAN_ERR_CNT
  if (cls & CAN_ERR_CNT) {
    info.has_counters = true;
    info.tx_error_count = d[6];
    info.rx_error_count = d[7];
  }
#endif
  return info;
}

}  // namespace ius::can
