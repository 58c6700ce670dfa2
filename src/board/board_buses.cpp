// Buses, drives and the F/T sensor: the CAN side of the board.
#include "board/board_sections.hpp"

namespace ius::board {

void parseBuses(const YamlField& field, std::vector<Bus>& buses) {
  for (const auto& item : field.sequence()) {
    item.allowKeys({"name", "driver", "interface", "bitrate", "fd", "data_bitrate"});
    Bus bus;
    bus.name = item.at("name").text();
    bus.driver = item.at("driver").oneOf({"virtual", "socketcan"}) == "virtual"
                     ? BusDriver::kVirtual
                     : BusDriver::kSocketCan;
    bus.interface = item.at("interface").text();
    bus.bitrate = static_cast<std::uint32_t>(item.at("bitrate").integerIn(10000, 1000000));
    if (auto fd = item.find("fd")) bus.fd = fd->boolean();
    if (bus.fd) {
      bus.data_bitrate =
          static_cast<std::uint32_t>(item.at("data_bitrate").integerIn(bus.bitrate, 8000000));
    }
    buses.push_back(bus);
  }
}

void parseDrives(const YamlField& field, std::vector<Drive>& drives) {
  for (const auto& item : field.sequence()) {
    item.allowKeys({"joint", "bus", "node_id", "gear_ratio", "encoder_counts_per_rev",
                    "rated_torque_mnm", "direction", "vendor_id", "product_code"});
    Drive drive;
    drive.joint = item.at("joint").text();
    drive.bus = item.at("bus").text();
    drive.node_id = static_cast<int>(item.at("node_id").integerIn(1, 127));
    drive.gear_ratio = item.at("gear_ratio").positive();
    drive.encoder_counts_per_rev = item.at("encoder_counts_per_rev").positive();
    drive.rated_torque_mnm = item.at("rated_torque_mnm").positive();
    if (auto direction = item.find("direction")) {
      drive.direction = static_cast<int>(direction->integerIn(-1, 1));
      if (drive.direction == 0) direction->fail("+1 or -1");
    }
    // CiA 301 identity: the master refuses a node that reports another drive.
    drive.vendor_id = static_cast<std::uint32_t>(item.at("vendor_id").integerIn(0, 0xFFFFFFFFLL));
    drive.product_code =
        static_cast<std::uint32_t>(item.at("product_code").integerIn(0, 0xFFFFFFFFLL));
    drives.push_back(drive);
  }
}

ForceTorqueSensor parseForceTorque(const YamlField& field) {
  field.allowKeys({"model", "bus", "base_id", "counts_per_force", "counts_per_torque",
                   "force_range_n", "torque_range_nm", "rate_hz"});
  ForceTorqueSensor ft;
  ft.model = field.at("model").oneOf({"ati_netft_can"});
  ft.bus = field.at("bus").text();
  ft.base_id = static_cast<std::uint32_t>(field.at("base_id").integerIn(0, 0x7F8));
  ft.counts_per_force = field.at("counts_per_force").positive();
  ft.counts_per_torque = field.at("counts_per_torque").positive();
  ft.force_range_n = field.at("force_range_n").positive();
  ft.torque_range_nm = field.at("torque_range_nm").positive();
  ft.rate_hz = field.at("rate_hz").positive();
  return ft;
}

}  // namespace ius::board
