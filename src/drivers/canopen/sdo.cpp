#include "drivers/canopen/sdo.hpp"

namespace ius::canopen {

namespace {
can::Frame sdoFrame(std::uint32_t cob, std::uint8_t cmd, std::uint16_t index, std::uint8_t sub,
                    std::uint32_t data) {
  std::uint8_t b[8] = {cmd, 0, 0, sub, 0, 0, 0, 0};
  can::putU16(b + 1, index);
  can::putU32(b + 4, data);
  return can::makeFrame(cob, b);
}
}  // namespace

can::Frame sdoDownloadRequest(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                              std::uint32_t value, std::uint8_t size) {
  // 0x23/0x27/0x2B/0x2F: expedited, size indicated, n = 4 - size unused bytes.
  const auto cmd = static_cast<std::uint8_t>(0x23 | ((4 - size) << 2));
  return sdoFrame(kSdoRxBase + node, cmd, index, sub, value);
}

can::Frame sdoUploadRequest(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  return sdoFrame(kSdoRxBase + node, 0x40, index, sub, 0);
}

can::Frame sdoAbort(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                    std::uint32_t code) {
  return sdoFrame(cob_id, 0x80, index, sub, code);
}

can::Frame sdoDownloadResponse(std::uint8_t node, std::uint16_t index, std::uint8_t sub) {
  return sdoFrame(kSdoTxBase + node, 0x60, index, sub, 0);
}

can::Frame sdoUploadResponse(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                             std::uint32_t value, std::uint8_t size) {
  const auto cmd = static_cast<std::uint8_t>(0x43 | ((4 - size) << 2));
  return sdoFrame(kSdoTxBase + node, cmd, index, sub, value);
}

can::Frame SdoClient::startDownload(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                                    std::uint8_t size, std::int64_t now_ns) {
  status_ = SdoStatus::kBusy;
  upload_ = false;
  index_ = index;
  sub_ = sub;
  started_ns_ = now_ns;
  abort_code_ = 0;
  return sdoDownloadRequest(node_, index, sub, value, size);
}

can::Frame SdoClient::startUpload(std::uint16_t index, std::uint8_t sub, std::int64_t now_ns) {
  status_ = SdoStatus::kBusy;
  upload_ = true;
  index_ = index;
  sub_ = sub;
  started_ns_ = now_ns;
  abort_code_ = 0;
  value_ = 0;
  size_ = 0;
  return sdoUploadRequest(node_, index, sub);
}

bool SdoClient::onFrame(const can::Frame& frame) {
  if (frame.isExtended() || frame.isRemote() || frame.id() != kSdoTxBase + node_ ||
      frame.size() != 8)
    return false;
  if (status_ != SdoStatus::kBusy) return true;  // a late answer to a finished transfer
  const std::uint8_t* d = frame.data();
  const std::uint8_t cmd = d[0];
  if (can::getU16(d + 1) != index_ || d[3] != sub_) return true;  // not for this transfer
  if (cmd == 0x80) {
    status_ = SdoStatus::kAborted;
    abort_code_ = can::getU32(d + 4);
    return true;
  }
  if (!upload_ && cmd == 0x60) {
    status_ = SdoStatus::kDone;
    return true;
  }
  if (upload_ && (cmd & 0xE0) == 0x40) {
    if ((cmd & 0x03) == 0x03) {  // expedited with size
      size_ = static_cast<std::uint8_t>(4 - ((cmd >> 2) & 0x03));
      value_ = can::getU32(d + 4);
      if (size_ < 4) value_ &= (1u << (8 * size_)) - 1u;
      status_ = SdoStatus::kDone;
      return true;
    }
    if ((cmd & 0x02) == 0x02) {  // expedited, size not indicated: 4 bytes
      size_ = 4;
      value_ = can::getU32(d + 4);
      status_ = SdoStatus::kDone;
      return true;
    }
  }
  // A segmented transfer or a wrong command: abort it on our side and tell the server.
  status_ = SdoStatus::kAborted;
  abort_code_ = abort::kBadCommand;
  pending_abort_ = true;
  return true;
}

SdoStatus SdoClient::poll(std::int64_t now_ns) {
  if (status_ == SdoStatus::kBusy && now_ns - started_ns_ > timeout_ns_) {
    status_ = SdoStatus::kTimedOut;
    abort_code_ = abort::kTimeout;
    pending_abort_ = true;
  }
  return status_;
}

bool SdoClient::takePendingAbort(can::Frame& frame) {
  if (!pending_abort_) return false;
  pending_abort_ = false;
  frame = sdoAbort(kSdoRxBase + node_, index_, sub_, abort_code_);
  return true;
}

}  // namespace ius::canopen
