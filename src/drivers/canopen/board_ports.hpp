#pragma once
// Opens the port a board bus names: the shared-memory virtual bus (driver: virtual, interface =
// bus name) or SocketCAN (driver: socketcan, interface = ifname), CAN FD as the board says.
// Start-up only; throws std::runtime_error naming the bus and the cause.
#include <memory>

#include "board/board.hpp"
#include "drivers/can/can_port.hpp"
#include "drivers/can/clock.hpp"

namespace ius::canopen {

// `clock` is used by the virtual bus (nullptr: CLOCK_MONOTONIC); SocketCAN stamps in the kernel.
std::unique_ptr<can::Port> openBusPort(const board::Bus& bus, const can::Clock* clock = nullptr);

}  // namespace ius::canopen
