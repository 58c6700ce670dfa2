#pragma once
// From the board to the master's configuration for one bus (drives in board order).
#include <string>

#include "board/board.hpp"
#include "drivers/canopen/master.hpp"

namespace ius::canopen {

// Throws std::invalid_argument naming the bus when it is unknown or has too many drives.
MasterConfig masterConfigForBus(const board::Board& board, const std::string& bus_name);
// The drives of the board (indices into board.drives) on that bus, in order.
std::vector<int> drivesOnBus(const board::Board& board, const std::string& bus_name);
DriveUnits unitsOf(const board::Drive& drive);

}  // namespace ius::canopen
