// ius-handeye: calibrates the flange camera's mount (board.yaml robot.frames.camera) with
// cv::calibrateHandEye over views of an ArUco grid board.
//
//   ius-handeye [--board DIR] [--poses 12] [--seed 1] [--mount-error dx,dy,dz,rx,ry,rz]
//   ius-handeye --board /etc/ius/boards/rtbox --recording DIR
//
// --board defaults to $IUS_BOARD, else the build tree's boards/sim or, installed,
// /etc/ius/boards/sim. --help exits 0; a bad argument (`--poses abc`, an unknown --method, a
// malformed --grid or --mount-error) exits 2.
// Sim (the default for a simulated board): the arm visits --poses views of the board on the
// table; --mount-error (mm and deg) makes the sim camera's true mount differ from the board's.
// Recording: a TUM-layout folder (ius_camera's SequenceWriter) whose groundtruth.txt holds the
// FLANGE pose in the base frame at each colour frame. Prints the camera line to paste under
// robot.frames in board.yaml (or writes it to --out).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>

#include "board/board.hpp"
#include "common/board_path.hpp"
#include "common/command_line.hpp"
#include "drivers/camera/recorded_sequence.hpp"
#include "perception/calib/sim_hand_eye.hpp"
#include "perception/core/pose.hpp"

namespace {

using namespace ius;
using namespace ius::perception;

// A --mount-error value "dx,dy,dz,rx,ry,rz" (mm, deg); empty string when it parses.
std::string parseMountError(const std::string& s, Eigen::Isometry3d& mount_error) {
  std::istringstream in(s);
  double v[6];
  char comma = ',';
  for (int i = 0; i < 6; ++i) {
    if (!(in >> v[i]) || (i < 5 && !(in >> comma && comma == ','))) {
      return "--mount-error '" + s + "': expected six comma-separated numbers (mm, deg)";
    }
  }
  if (in >> comma) return "--mount-error '" + s + "': expected six comma-separated numbers";
  mount_error = perturbation(Eigen::Vector3d(v[3], v[4], v[5]) * (M_PI / 180.0),
                             Eigen::Vector3d(v[0], v[1], v[2]) * 1e-3);
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  std::string board_dir = paths::defaultBoardDir().string();
  std::string out, recording, mount_error, grid;
  HandEyeSimOptions sim;
  HandEyeMethod method = HandEyeMethod::kPark;
  CLI::App app{
      "ius-handeye: hand-eye calibration of the flange camera (cv::calibrateHandEye over ArUco "
      "grid views); prints the camera line for robot.frames in board.yaml"};
  app.add_option("--board", board_dir, "board directory ($IUS_BOARD overrides the default)")
      ->capture_default_str();
  app.add_option("--out", out, "write the camera frame here instead of stdout");
  app.add_option("--recording", recording,
                 "TUM-layout folder whose groundtruth.txt holds the flange poses (real camera)");
  const std::map<std::string, HandEyeMethod> methods{{"park", HandEyeMethod::kPark},
                                                     {"tsai", HandEyeMethod::kTsai},
                                                     {"horaud", HandEyeMethod::kHoraud},
                                                     {"andreff", HandEyeMethod::kAndreff},
                                                     {"daniilidis", HandEyeMethod::kDaniilidis}};
  app.add_option("--method", method, "solver")
      ->transform(CLI::CheckedTransformer(methods, CLI::ignore_case));
  app.add_option("--grid", grid, "ArUco grid COLSxROWS, e.g. 5x4");
  app.add_option("--marker-m", sim.board.marker_size_m, "marker side in m")
      ->check(ius::cli::positiveNumber());
  app.add_option("--separation-m", sim.board.separation_m, "gap between markers in m")
      ->check(ius::cli::positiveNumber());
  app.add_option("--first-id", sim.board.first_id, "id of the first marker")
      ->check(ius::cli::nonNegativeNumber());
  auto* dictionary = app.add_option("--dictionary", sim.board.dictionary,
                                    "ArUco dictionary (default: the board's markers)");
  app.add_option("--poses", sim.poses, "(sim) views to visit")->check(ius::cli::positiveNumber());
  app.add_option("--seed", sim.seed, "(sim) noise seed");
  app.add_option("--mount-error", mount_error,
                 "(sim) true mount minus the board's: dx,dy,dz,rx,ry,rz in mm and deg");
  if (const auto exit = cli::parse(app, argc, argv)) return *exit;
  auto usageError = [&](const std::string& error) {
    std::fprintf(stderr, "%s: %s\nRun with --help for the usage.\n", app.get_name().c_str(),
                 error.c_str());
    return cli::kUsageExitCode;
  };
  if (!grid.empty()) {
    char tail = 0;
    if (std::sscanf(grid.c_str(), "%dx%d%c", &sim.board.markers_x, &sim.board.markers_y, &tail) !=
        2) {
      return usageError("--grid '" + grid + "': expected COLSxROWS, e.g. 5x4");
    }
  }
  if (!mount_error.empty()) {
    if (const auto error = parseMountError(mount_error, sim.mount_error); !error.empty()) {
      return usageError(error);
    }
  }
  const bool dictionary_given = dictionary->count() > 0;
  try {
    const board::Board board = board::loadBoard(board_dir);
    if (!dictionary_given && board.markers) sim.board.dictionary = board.markers->dictionary;
    validateBoard(sim.board);
    std::vector<HandEyeSample> samples;
    std::string source;
    if (!recording.empty()) {
      if (!board.camera) throw std::invalid_argument("board has no sensors.camera section");
      const CameraIntrinsics k = intrinsicsFromBoard(*board.camera);
      const camera::SequenceReader reader(recording);
      for (std::size_t f = 0; f < reader.size(); ++f) {
        const camera::RgbdFrame frame = reader.frame(f);
        const BoardPose seen = estimateBoardPose(frame.color, k, sim.board);
        if (!seen.ok()) {
          std::cerr << "frame " << f << " skipped: " << seen.error << "\n";
          continue;
        }
        samples.push_back({frame.base_T_camera, seen.camera_T_board});
      }
      source = "recording " + recording;
    } else {
      if (!board.simulated) {
        return usageError("board '" + board.name +
                          "' is not simulated: give --recording DIR of board views");
      }
      const HandEyeCapture capture = captureHandEyeSim(board, sim);
      for (const auto& s : capture.skipped) std::cerr << "skipped " << s << "\n";
      samples = capture.samples;
      source = "sim, " + std::to_string(samples.size()) + " of " + std::to_string(sim.poses) +
               " poses, mean reprojection " + std::to_string(capture.mean_reprojection_rms_px) +
               " px";
      const Eigen::Isometry3d& t = capture.true_flange_T_camera;
      std::cerr << "sim true mount: xyz [" << t.translation().transpose() << "]\n";
    }
    const HandEyeResult result = solveHandEye(samples, method);
    const std::string yaml =
        toolFrameYaml("camera", result.flange_T_camera,
                      result.report() + "source: " + source + "\npaste under robot.frames");
    if (out.empty()) {
      std::cout << yaml;
    } else {
      std::ofstream file(out);
      if (!(file << yaml)) throw std::runtime_error("cannot write --out '" + out + "'");
      std::cerr << result.report() << "wrote " << out << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "ius-handeye: " << e.what() << "\n";
    return 1;
  }
}
