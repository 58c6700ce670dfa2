#pragma once
// Expedited SDO (CiA 301): frame layouts for both sides, and a non-blocking client for one node
// that handles aborts and timeouts. Segmented transfers are not supported (the master only
// writes and reads objects of at most 4 bytes); a server that starts one is aborted.
#include <cstdint>

#include "drivers/can/can_frame.hpp"
#include "drivers/canopen/canopen_ids.hpp"

namespace ius::canopen {

// Client -> server requests.
can::Frame sdoDownloadRequest(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                              std::uint32_t value, std::uint8_t size);
can::Frame sdoUploadRequest(std::uint8_t node, std::uint16_t index, std::uint8_t sub);
can::Frame sdoAbort(std::uint32_t cob_id, std::uint16_t index, std::uint8_t sub,
                    std::uint32_t code);
// Server -> client responses.
can::Frame sdoDownloadResponse(std::uint8_t node, std::uint16_t index, std::uint8_t sub);
can::Frame sdoUploadResponse(std::uint8_t node, std::uint16_t index, std::uint8_t sub,
                             std::uint32_t value, std::uint8_t size);

enum class SdoStatus { kIdle, kBusy, kDone, kAborted, kTimedOut };

class SdoClient {
 public:
  SdoClient() = default;
  SdoClient(std::uint8_t node, std::int64_t timeout_ns) : node_(node), timeout_ns_(timeout_ns) {}

  // Each starts one transfer; the frame to send is returned (the caller owns the port).
  can::Frame startDownload(std::uint16_t index, std::uint8_t sub, std::uint32_t value,
                           std::uint8_t size, std::int64_t now_ns);
  can::Frame startUpload(std::uint16_t index, std::uint8_t sub, std::int64_t now_ns);
  // Offers a received frame; true when it was this client's response (consumed).
  bool onFrame(const can::Frame& frame);
  // Advances timeouts; returns the transfer's status.
  SdoStatus poll(std::int64_t now_ns);

  SdoStatus status() const { return status_; }
  std::uint32_t abortCode() const { return abort_code_; }
  std::uint32_t uploadedValue() const { return value_; }
  std::uint8_t uploadedSize() const { return size_; }
  std::uint16_t index() const { return index_; }
  std::uint8_t subindex() const { return sub_; }
  // An abort the client itself raises (e.g. a segmented upload), to be sent to the server.
  bool takePendingAbort(can::Frame& frame);

 private:
  std::uint8_t node_ = 0;
  std::int64_t timeout_ns_ = 0;
  SdoStatus status_ = SdoStatus::kIdle;
  bool upload_ = false;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  std::int64_t started_ns_ = 0;
  std::uint32_t abort_code_ = 0;
  std::uint32_t value_ = 0;
  std::uint8_t size_ = 0;
  bool pending_abort_ = false;
};

}  // namespace ius::canopen
