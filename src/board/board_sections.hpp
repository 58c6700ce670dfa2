#pragma once
// One parser per board section; each validates its own fields. Cross-section checks (a drive's
// bus exists, node ids are unique, force limits within the F/T range) are in board_loader.cpp;
// the checks against the URDF (drive order, joint limits) in board_urdf.cpp.
#include <filesystem>

#include "board/board.hpp"
#include "board/yaml_field.hpp"

namespace ius::board {

Offset parseOffset(const YamlField& field);
void parseRobot(const YamlField& field, const std::filesystem::path& board_dir, Robot& robot);
void parseControl(const YamlField& field, Control& control);
void parseGains(const YamlField& field, Gains& gains);
void parseFriction(const YamlField& field, GazFriction& friction);  // phi1..3, board_control.cpp
void parseLimits(const YamlField& field, Limits& limits);
void parseScan(const YamlField& field, Scan& scan);  // board_scan.cpp
void parseBuses(const YamlField& field, std::vector<Bus>& buses);
void parseDrives(const YamlField& field, std::vector<Drive>& drives);
ForceTorqueSensor parseForceTorque(const YamlField& field);
Camera parseCamera(const YamlField& field);
Markers parseMarkers(const YamlField& field);
void parsePlant(const YamlField& field, PlantConfig& plant);  // board_plant.cpp
// The `ultrasound:` section and the phantom file it names (board_ultrasound.cpp); after the
// limits (the contact force it may use stays below theirs). Fills board.ultrasound.
void parseUltrasound(const YamlField& field, Board& board);
// After every section is parsed: the URDF is a sound tree, the drives name its moving joints
// base to flange, and the joint limits stay within its <limit>s (board_urdf.cpp).
void checkAgainstUrdf(const Board& board, const YamlField& root);

}  // namespace ius::board
