#include <set>
#include <sstream>
#include <utility>

#include "board/board.hpp"
#include "board/board_error.hpp"
#include "board/board_sections.hpp"

namespace ius::board {

const ToolFrame* Board::frame(const std::string& frame_name) const {
  for (const auto& tool_frame : robot.frames) {
    if (tool_frame.name == frame_name) return &tool_frame;
  }
  return nullptr;
}

const Bus* Board::bus(const std::string& bus_name) const {
  for (const auto& candidate : buses) {
    if (candidate.name == bus_name) return &candidate;
  }
  return nullptr;
}

namespace {

// Checks that span sections: references between buses, drives and sensors, force limits
// against the F/T sensor's range.
void crossCheck(const Board& board, const YamlField& root) {
  std::set<std::string> bus_names;
  for (const auto& bus : board.buses) {
    if (!bus_names.insert(bus.name).second) {
      root.at("buses").fail("unique bus names ('" + bus.name + "' appears twice)");
    }
  }
  const YamlField drive_list = root.at("drives");
  if (board.drives.size() != static_cast<std::size_t>(kArmDof)) {
    drive_list.fail("one drive for each of the " + std::to_string(kArmDof) + " joints (found " +
                    std::to_string(board.drives.size()) + ")");
  }
  std::set<std::pair<std::string, int>> nodes;
  std::set<std::string> joints;
  const std::vector<YamlField> drive_fields = drive_list.sequence();
  for (std::size_t i = 0; i < board.drives.size(); ++i) {
    const Drive& drive = board.drives[i];
    const YamlField& field = drive_fields[i];
    if (board.bus(drive.bus) == nullptr) field.at("bus").fail("the name of a bus in 'buses'");
    if (!nodes.insert({drive.bus, drive.node_id}).second) {
      field.at("node_id").fail("a node id not used by another node on bus '" + drive.bus + "'");
    }
    if (!joints.insert(drive.joint).second) field.at("joint").fail("one drive per joint");
  }
  if (board.ft) {
    const YamlField ft_field = root.at("sensors").at("ft");
    if (board.bus(board.ft->bus) == nullptr)
      ft_field.at("bus").fail("the name of a bus in 'buses'");
    // A limit the sensor cannot measure never trips: the reading saturates below it.
    const YamlField force = root.at("limits").at("force");
    std::ostringstream expected;
    expected << "a force below the F/T sensor's range of " << board.ft->force_range_n
             << " N (sensors.ft.force_range_n)";
    for (const char* key : {"contact_warn_n", "contact_limit_n", "total_limit_n"}) {
      const YamlField limit = force.at(key);
      if (!(limit.number() < board.ft->force_range_n)) limit.fail(expected.str());
    }
  }
}

}  // namespace

Board loadBoard(const std::filesystem::path& dir_or_file) {
  const std::filesystem::path file =
      std::filesystem::is_directory(dir_or_file) ? dir_or_file / "board.yaml" : dir_or_file;
  YAML::Node document;
  try {
    document = YAML::LoadFile(file.string());
  } catch (const YAML::BadFile&) {
    throw BoardError(file.string() + ": cannot be read (expected a board.yaml)");
  } catch (const YAML::Exception& error) {
    throw BoardError(file.string() + ": not valid YAML: " + error.what());
  }
  rejectDuplicateKeys(document, file.string(), "");
  const YamlField root(document, file.string(), "");
  root.allowKeys({"name", "description", "simulated", "robot", "control", "gains", "limits", "scan",
                  "buses", "drives", "sensors", "plant", "ultrasound"});

  Board board;
  board.directory = std::filesystem::absolute(file).parent_path();
  board.name = root.at("name").text();
  board.simulated = root.at("simulated").boolean();
  parseRobot(root.at("robot"), board.directory, board.robot);
  parseControl(root.at("control"), board.control);
  parseGains(root.at("gains"), board.gains);
  parseLimits(root.at("limits"), board.limits);
  if (auto scan = root.find("scan")) parseScan(*scan, board.scan);
  if (auto buses = root.find("buses")) parseBuses(*buses, board.buses);
  parseDrives(root.at("drives"), board.drives);
  if (auto sensors = root.find("sensors")) {
    sensors->allowKeys({"ft", "camera", "markers"});
    if (auto ft = sensors->find("ft")) board.ft = parseForceTorque(*ft);
    if (auto camera = sensors->find("camera")) board.camera = parseCamera(*camera);
    if (auto markers = sensors->find("markers")) board.markers = parseMarkers(*markers);
  }
  if (board.ft) {
    const ToolFrame* sensor_frame = board.frame("ft_sensor");
    if (sensor_frame == nullptr) {
      root.at("robot").at("frames").at("ft_sensor").fail("the F/T sensor frame on the flange");
    }
    board.ft->on_flange = sensor_frame->on_flange;
  }
  if (auto plant = root.find("plant")) parsePlant(*plant, board.plant.emplace());
  crossCheck(board, root);
  checkAgainstUrdf(board, root);
  // After the limits: the contact force it may use stays below theirs.
  if (auto us = root.find("ultrasound")) parseUltrasound(*us, board);
  return board;
}

}  // namespace ius::board
