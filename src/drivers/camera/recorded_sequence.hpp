#pragma once
// RGB-D sequences in the TUM RGB-D layout: rgb/<t>.png (8-bit colour: BGR, BGRA or grey, read
// back as written), depth/<t>.png (16-bit depth,
// scaled by depth_scale per metre, TUM uses 5000, we write 1000 = mm), rgb.txt and depth.txt
// ("timestamp filename" lines, '#' comments) and groundtruth.txt ("timestamp tx ty tz qx qy qz qw",
// the camera pose in the base frame). Replay pairs each colour frame with the depth and pose of
// the same timestamp.
#include <filesystem>
#include <vector>

#include "drivers/camera/rgbd_frame.hpp"

namespace ius::camera {

class SequenceWriter {
 public:
  // Creates the folder layout; throws std::runtime_error naming the path on failure.
  explicit SequenceWriter(std::filesystem::path root, double depth_scale = 1000.0);
  ~SequenceWriter();
  void write(const RgbdFrame& frame);

 private:
  std::filesystem::path root_;
  double depth_scale_;
  std::vector<std::string> rgb_lines_, depth_lines_, pose_lines_;
  void flush();
};

class SequenceReader {
 public:
  // Reads the index files; throws std::runtime_error naming the file and line on bad input.
  explicit SequenceReader(std::filesystem::path root, double depth_scale = 1000.0);
  std::size_t size() const { return rgb_.size(); }
  // Loads frame i (colour, depth, timestamp and pose).
  RgbdFrame frame(std::size_t i) const;

 private:
  struct Entry {
    double t = 0;
    std::string file;
  };
  std::filesystem::path root_;
  double depth_scale_;
  std::vector<Entry> rgb_, depth_;
  std::vector<std::pair<double, Eigen::Isometry3d>> poses_;
};

}  // namespace ius::camera
