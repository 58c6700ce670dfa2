#include "drivers/camera/recorded_sequence.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace ius::camera {
namespace {

std::string stamp(double t) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6f", t);
  return buf;
}

std::vector<std::vector<std::string>> readIndex(const std::filesystem::path& path, size_t fields) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("sequence: cannot open " + path.string());
  std::vector<std::vector<std::string>> rows;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::vector<std::string> row;
    for (std::string w; s >> w;) row.push_back(w);
    if (row.size() != fields) {
      throw std::runtime_error("sequence: " + path.string() + ":" + std::to_string(n) + " has " +
                               std::to_string(row.size()) + " fields, expected " +
                               std::to_string(fields));
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace

SequenceWriter::SequenceWriter(std::filesystem::path root, double depth_scale)
    : root_(std::move(root)), depth_scale_(depth_scale) {
  std::error_code ec;
  std::filesystem::create_directories(root_ / "rgb", ec);
  std::filesystem::create_directories(root_ / "depth", ec);
  if (ec)
    throw std::runtime_error("sequence: cannot create " + root_.string() + ": " + ec.message());
}

SequenceWriter::~SequenceWriter() {
  try {
    flush();
  } catch (...) {
  }
}

void SequenceWriter::write(const RgbdFrame& frame) {
  const std::string t = stamp(frame.timestamp_s);
  cv::Mat depth;
  frame.depth.convertTo(depth, CV_16U, frame.depth_unit_m * depth_scale_);
  if (!cv::imwrite((root_ / "rgb" / (t + ".png")).string(), frame.color) ||
      !cv::imwrite((root_ / "depth" / (t + ".png")).string(), depth)) {
    throw std::runtime_error("sequence: cannot write frame " + t + " under " + root_.string());
  }
  rgb_lines_.push_back(t + " rgb/" + t + ".png");
  depth_lines_.push_back(t + " depth/" + t + ".png");
  const Eigen::Quaterniond q(frame.base_T_camera.linear());
  const Eigen::Vector3d p = frame.base_T_camera.translation();
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s %.9f %.9f %.9f %.12f %.12f %.12f %.12f", t.c_str(), p.x(),
                p.y(), p.z(), q.x(), q.y(), q.z(), q.w());
  pose_lines_.push_back(buf);
  flush();
}

void SequenceWriter::flush() {
  auto put = [&](const char* name, const char* header, const std::vector<std::string>& lines) {
    std::ofstream out(root_ / name);
    out << header;
    for (const auto& l : lines) out << l << '\n';
    if (!out) throw std::runtime_error("sequence: cannot write " + (root_ / name).string());
  };
  put("rgb.txt", "# colour images\n# timestamp filename\n", rgb_lines_);
  put("depth.txt", "# depth images\n# timestamp filename\n", depth_lines_);
  put("groundtruth.txt",
      "# camera pose in the robot base frame\n# timestamp tx ty tz qx qy qz qw\n", pose_lines_);
}

SequenceReader::SequenceReader(std::filesystem::path root, double depth_scale)
    : root_(std::move(root)), depth_scale_(depth_scale) {
  for (const auto& r : readIndex(root_ / "rgb.txt", 2)) rgb_.push_back({std::stod(r[0]), r[1]});
  for (const auto& r : readIndex(root_ / "depth.txt", 2)) depth_.push_back({std::stod(r[0]), r[1]});
  for (const auto& r : readIndex(root_ / "groundtruth.txt", 8)) {
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.translation() = Eigen::Vector3d(std::stod(r[1]), std::stod(r[2]), std::stod(r[3]));
    pose.linear() =
        Eigen::Quaterniond(std::stod(r[7]), std::stod(r[4]), std::stod(r[5]), std::stod(r[6]))
            .normalized()
            .toRotationMatrix();
    poses_.emplace_back(std::stod(r[0]), pose);
  }
}

RgbdFrame SequenceReader::frame(std::size_t i) const {
  if (i >= rgb_.size())
    throw std::out_of_range("sequence: frame " + std::to_string(i) + " of " +
                            std::to_string(rgb_.size()));
  const double t = rgb_[i].t;
  auto nearest = [t](const auto& list, auto time_of) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < list.size(); ++k)
      if (std::abs(time_of(list[k]) - t) < std::abs(time_of(list[best]) - t)) best = k;
    return best;
  };
  if (depth_.empty() || poses_.empty())
    throw std::runtime_error("sequence: no depth or poses in " + root_.string());
  const auto& d = depth_[nearest(depth_, [](const Entry& e) { return e.t; })];
  const auto& p = poses_[nearest(poses_, [](const auto& e) { return e.first; })];
  RgbdFrame f;
  // Colour as recorded: BGR, BGRA or grey (an IR stream) stay what they were.
  f.color = cv::imread((root_ / rgb_[i].file).string(), cv::IMREAD_UNCHANGED);
  f.depth = cv::imread((root_ / d.file).string(), cv::IMREAD_ANYDEPTH);
  if (f.color.empty() || f.depth.empty() || f.depth.type() != CV_16U) {
    throw std::runtime_error("sequence: cannot read frame at " + stamp(t) + " in " +
                             root_.string());
  }
  if (f.color.type() != CV_8UC1 && f.color.type() != CV_8UC3 && f.color.type() != CV_8UC4) {
    throw std::runtime_error("sequence: " + (root_ / rgb_[i].file).string() + " has type " +
                             std::to_string(f.color.type()) + ", not 8-bit grey, BGR or BGRA");
  }
  f.depth_unit_m = 1.0 / depth_scale_;
  f.timestamp_s = t;
  f.base_T_camera = p.second;
  return f;
}

}  // namespace ius::camera
