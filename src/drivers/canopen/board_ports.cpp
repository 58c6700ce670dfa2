#include "drivers/canopen/board_ports.hpp"

#include "drivers/can/socketcan_port.hpp"
#include "drivers/can/virtual_bus.hpp"

namespace ius::canopen {

std::unique_ptr<can::Port> openBusPort(const board::Bus& bus, const can::Clock* clock) {
  if (bus.driver == board::BusDriver::kVirtual) {
    can::VirtualBusOptions options;
    options.rates = can::BitRates{bus.bitrate, bus.fd ? bus.data_bitrate : 0};
    options.fd = bus.fd;
    options.clock = clock;
    return std::make_unique<can::VirtualBusPort>(bus.interface, options);
  }
  can::SocketCanOptions options;
  options.fd = bus.fd;
  return std::make_unique<can::SocketCanPort>(bus.interface, options);
}

}  // namespace ius::canopen
