// ius-handeye: calibrates the flange camera's mount (board.yaml robot.frames.camera) with
// cv::calibrateHandEye over views of an ArUco grid board.
//
//   ius-handeye --board boards/sim [--poses 12] [--seed 1] [--mount-error dx,dy,dz,rx,ry,rz]
//   ius-handeye --board boards/rtbox --recording DIR
//
// Sim (the default for a simulated board): the arm visits --poses views of the board on the
// table; --mount-error (mm and deg) makes the sim camera's true mount differ from the board's.
// Recording: a TUM-layout folder (ius_camera's SequenceWriter) whose groundtruth.txt holds the
// FLANGE pose in the base frame at each colour frame. Prints the camera line to paste under
// robot.frames in board.yaml (or writes it to --out).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "board/board.hpp"
#include "drivers/camera/recorded_sequence.hpp"
#include "perception/calib/sim_hand_eye.hpp"
#include "perception/core/pose.hpp"

namespace {

using namespace ius;
using namespace ius::perception;

[[noreturn]] void usage(const std::string& error) {
  std::cerr << "ius-handeye: " << error << "\n"
            << "usage: ius-handeye --board DIR [--out FILE] [--method park|tsai|horaud|andreff|"
               "daniilidis]\n"
            << "                   [--grid COLSxROWS] [--marker-m M] [--separation-m M] "
               "[--first-id N]\n"
            << "                   (sim) [--poses N] [--seed S] [--mount-error dx,dy,dz,rx,ry,rz]"
               " (mm, deg)\n"
            << "                   (real) --recording DIR (groundtruth.txt = flange poses)\n";
  std::exit(2);
}

HandEyeMethod parseMethod(const std::string& s) {
  if (s == "park") return HandEyeMethod::kPark;
  if (s == "tsai") return HandEyeMethod::kTsai;
  if (s == "horaud") return HandEyeMethod::kHoraud;
  if (s == "andreff") return HandEyeMethod::kAndreff;
  if (s == "daniilidis") return HandEyeMethod::kDaniilidis;
  usage("--method '" + s + "' is not one of park, tsai, horaud, andreff, daniilidis");
}

Eigen::Isometry3d parseMountError(const std::string& s) {
  std::istringstream in(s);
  double v[6];
  char comma = ',';
  for (int i = 0; i < 6; ++i) {
    if (!(in >> v[i]) || (i < 5 && !(in >> comma && comma == ','))) {
      usage("--mount-error '" + s + "': expected six comma-separated numbers");
    }
  }
  return perturbation(Eigen::Vector3d(v[3], v[4], v[5]) * (M_PI / 180.0),
                      Eigen::Vector3d(v[0], v[1], v[2]) * 1e-3);
}

}  // namespace

int main(int argc, char** argv) {
  std::string board_dir, out, recording;
  HandEyeSimOptions sim;
  HandEyeMethod method = HandEyeMethod::kPark;
  bool dictionary_given = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--board")
        board_dir = value();
      else if (a == "--out")
        out = value();
      else if (a == "--recording")
        recording = value();
      else if (a == "--method")
        method = parseMethod(value());
      else if (a == "--poses")
        sim.poses = std::stoi(value());
      else if (a == "--seed")
        sim.seed = std::stoull(value());
      else if (a == "--mount-error")
        sim.mount_error = parseMountError(value());
      else if (a == "--marker-m")
        sim.board.marker_size_m = std::stod(value());
      else if (a == "--separation-m")
        sim.board.separation_m = std::stod(value());
      else if (a == "--first-id")
        sim.board.first_id = std::stoi(value());
      else if (a == "--dictionary")
        sim.board.dictionary = value(), dictionary_given = true;
      else if (a == "--grid") {
        const std::string g = value();
        if (std::sscanf(g.c_str(), "%dx%d", &sim.board.markers_x, &sim.board.markers_y) != 2)
          usage("--grid '" + g + "': expected COLSxROWS, e.g. 5x4");
      } else if (a == "--help" || a == "-h")
        usage("help");
      else
        usage("unknown argument '" + a + "'");
    } catch (const std::logic_error&) {
      usage(a + ": '" + argv[i] + "' is not a number");
    }
  }
  if (board_dir.empty()) usage("--board is required");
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
        const RgbdFrame frame = reader.frame(f);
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
        usage("board '" + board.name + "' is not simulated: give --recording DIR of board views");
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
