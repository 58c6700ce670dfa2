// The SocketCAN backend without a CAN socket: read/write codecs, control messages and
// error-frame decoding; and opening a port fails with a message naming the interface.
#include <catch2/catch.hpp>

#include <sys/time.h>

#include <cstring>

#include "drivers/can/socketcan_port.hpp"

using namespace ius::can;

TEST_CASE("reads of 16 and 72 bytes decode to classical and FD frames", "[can][socketcan]") {
  can_frame cf{};
  cf.can_id = 0x181;
  cf.len = 3;
  cf.data[0] = 9;
  cf.data[2] = 7;
  auto f = decodeSocketCanRead(&cf, CAN_MTU);
  REQUIRE(f);
  CHECK_FALSE(f->fd);
  CHECK(f->id() == 0x181);
  CHECK(f->size() == 3);
  CHECK(f->data()[2] == 7);
  canfd_frame fd{};
  fd.can_id = 0x12345 | CAN_EFF_FLAG;
  fd.len = 48;
  fd.flags = CANFD_BRS;
  fd.data[47] = 0x5A;
  f = decodeSocketCanRead(&fd, CANFD_MTU);
  REQUIRE(f);
  CHECK(f->fd);
  CHECK(f->isExtended());
  CHECK(f->id() == 0x12345);
  CHECK(f->data()[47] == 0x5A);
  CHECK_FALSE(decodeSocketCanRead(&fd, 20));
  cf.len = 9;
  CHECK_FALSE(decodeSocketCanRead(&cf, CAN_MTU));
  // And back: the write size follows the frame kind.
  std::uint8_t buffer[CANFD_MTU];
  CHECK(encodeSocketCanWrite(*decodeSocketCanRead(&fd, CANFD_MTU), buffer) == CANFD_MTU);
  CHECK(std::memcmp(buffer, &fd, CANFD_MTU) == 0);
  const std::uint8_t d[2] = {1, 2};
  CHECK(encodeSocketCanWrite(makeFrame(0x10, d), buffer) == CAN_MTU);
}

TEST_CASE("SO_TIMESTAMP and SO_RXQ_OVFL are read from the control messages", "[can][socketcan]") {
  alignas(cmsghdr)
      std::uint8_t control[CMSG_SPACE(sizeof(timeval)) + CMSG_SPACE(sizeof(std::uint32_t))] = {};
  msghdr msg{};
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  cmsghdr* c = CMSG_FIRSTHDR(&msg);
  c->cmsg_level = SOL_SOCKET;
  c->cmsg_type = SCM_TIMESTAMP;
  c->cmsg_len = CMSG_LEN(sizeof(timeval));
  const timeval tv{1436509052, 249713};
  std::memcpy(CMSG_DATA(c), &tv, sizeof tv);
  c = CMSG_NXTHDR(&msg, c);
  REQUIRE(c != nullptr);
  c->cmsg_level = SOL_SOCKET;
  c->cmsg_type = SO_RXQ_OVFL;
  c->cmsg_len = CMSG_LEN(sizeof(std::uint32_t));
  const std::uint32_t drops = 42;
  std::memcpy(CMSG_DATA(c), &drops, sizeof drops);
  const ReceiveMeta meta = parseReceiveControl(msg);
  CHECK(meta.has_timestamp);
  CHECK(meta.timestamp_ns == 1436509052249713000);
  CHECK(meta.has_drop_count);
  CHECK(meta.drop_count == 42);
  msghdr empty{};
  const ReceiveMeta none = parseReceiveControl(empty);
  CHECK_FALSE(none.has_timestamp);
  CHECK_FALSE(none.has_drop_count);
}

TEST_CASE("error frames decode into bus-off, controller and counter details", "[can][socketcan]") {
  Frame f;
  f.raw.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  f.raw.len = CAN_ERR_DLC;
  CHECK(f.isError());
  ErrorFrameInfo info = decodeErrorFrame(f);
  CHECK(info.bus_off);
  CHECK_FALSE(info.no_ack);
  f.raw.can_id = CAN_ERR_FLAG | CAN_ERR_CRTL | CAN_ERR_CNT;
  f.raw.data[1] = CAN_ERR_CRTL_TX_PASSIVE;
  f.raw.data[6] = 130;
  f.raw.data[7] = 12;
  info = decodeErrorFrame(f);
  CHECK_FALSE(info.bus_off);
  CHECK(info.error_passive);
  CHECK_FALSE(info.error_warning);
  CHECK(info.has_counters);
  CHECK(info.tx_error_count == 130);
  CHECK(info.rx_error_count == 12);
  f.raw.can_id = CAN_ERR_FLAG | CAN_ERR_ACK | CAN_ERR_RESTARTED;
  info = decodeErrorFrame(f);
  CHECK(info.no_ack);
  CHECK(info.restarted);
  CHECK_FALSE(decodeErrorFrame(makeFrame(0x40, {})).bus_off);  // a data frame is not an error
}

TEST_CASE("opening a SocketCAN port that cannot exist names the interface and the errno",
          "[can][socketcan]") {
  try {
    SocketCanPort port("iusnocan0", SocketCanOptions{});
    FAIL("opened a port on an interface that does not exist");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    CHECK(what.find("iusnocan0") != std::string::npos);
    CHECK(what.find("failed") != std::string::npos);
  }
  CHECK_THROWS_AS(SocketCanPort("", SocketCanOptions{}), std::runtime_error);
}

TEST_CASE("the bus-off supervisor restarts a bus-off port from its own thread",
          "[can][socketcan]") {
  struct FakePort final : Port {
    SendStatus send(const Frame&) override { return SendStatus::kOk; }
    bool receive(Frame&) override { return false; }
    PortStatistics statistics() const override { return {}; }
    BusState state() const override {
      return off.load() ? BusState::kBusOff : BusState::kErrorActive;
    }
    bool fdEnabled() const override { return false; }
    const char* name() const override { return "fake"; }
    std::atomic<bool> off{true};
  } port;
  std::atomic<int> calls{0};
  std::atomic<std::thread::id> caller{};
  {
    BusOffSupervisor supervisor(port, "can7", 1, [&](const std::string& ifname) {
      CHECK(ifname == "can7");
      caller.store(std::this_thread::get_id());
      if (++calls == 3) port.off.store(false);  // recovered after the third restart
      return true;
    });
    for (int i = 0; i < 2000 && calls.load() < 3; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    CHECK(supervisor.restarts() == 3);
  }
  CHECK(calls.load() == 3);
  CHECK(caller.load() != std::this_thread::get_id());
}
