#include "drivers/canopen/board_master_config.hpp"

#include <cmath>
#include <stdexcept>

namespace ius::canopen {

DriveUnits unitsOf(const board::Drive& drive) {
  DriveUnits u;
  u.gear_ratio = drive.gear_ratio;
  u.encoder_counts_per_rev = drive.encoder_counts_per_rev;
  u.rated_torque_mnm = drive.rated_torque_mnm;
  u.direction = drive.direction;
  return u;
}

std::vector<int> drivesOnBus(const board::Board& board, const std::string& bus_name) {
  std::vector<int> out;
  for (int i = 0; i < static_cast<int>(board.drives.size()); ++i) {
    if (board.drives[i].bus == bus_name) out.push_back(i);
  }
  return out;
}

MasterConfig masterConfigForBus(const board::Board& board, const std::string& bus_name) {
  const board::Bus* bus = board.bus(bus_name);
  if (!bus) throw std::invalid_argument("board '" + board.name + "' has no bus '" + bus_name + "'");
  const auto drives = drivesOnBus(board, bus_name);
  if (drives.empty() || static_cast<int>(drives.size()) > kMaxDrivesPerBus) {
    throw std::invalid_argument("bus '" + bus_name + "' has " + std::to_string(drives.size()) +
                                " drives: expected 1.." + std::to_string(kMaxDrivesPerBus));
  }
  MasterConfig config;
  config.drive_count = static_cast<int>(drives.size());
  for (int k = 0; k < config.drive_count; ++k) {
    const board::Drive& d = board.drives[drives[k]];
    config.drives[k].node_id = static_cast<std::uint8_t>(d.node_id);
    config.drives[k].units = unitsOf(d);
    config.drives[k].vendor_id = d.vendor_id;
    config.drives[k].product_code = d.product_code;
  }
  return config;
}

}  // namespace ius::canopen
