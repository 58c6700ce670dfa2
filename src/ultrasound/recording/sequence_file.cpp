#include "ultrasound/recording/sequence_file.hpp"

#include <charconv>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <string_view>

namespace ius::ultrasound {
namespace {

constexpr double kMmPerM = 1000.0;

// Shortest text that reads back to the same double.
std::string number(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

std::string frameKey(std::size_t index, std::string_view field) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "Seq_Frame%04zu_", index);
  return std::string(buffer) + std::string(field);
}

[[noreturn]] void fail(const std::filesystem::path& path, const std::string& what) {
  throw SequenceFileError("sequence file " + path.string() + ": " + what);
}

std::string trim(std::string_view text) {
  const auto first = text.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  const auto last = text.find_last_not_of(" \t\r");
  return std::string(text.substr(first, last - first + 1));
}

// The whitespace-separated numbers of a field; exactly `count` of them, or an error naming it.
std::vector<double> numbers(const std::filesystem::path& path, const std::string& field,
                            const std::string& value, std::size_t count) {
  std::vector<double> out;
  const char* p = value.data();
  const char* end = value.data() + value.size();
  while (p < end) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    if (p == end) break;
    double x = 0.0;
    const auto result = std::from_chars(p, end, x);
    if (result.ec != std::errc()) fail(path, field + " = '" + value + "' is not a list of numbers");
    out.push_back(x);
    p = result.ptr;
  }
  if (out.size() != count) {
    fail(path, field + " = '" + value + "' has " + std::to_string(out.size()) +
                   " numbers, expected " + std::to_string(count));
  }
  return out;
}

void checkGeometry(const std::vector<RecordedFrame>& frames) {
  if (frames.empty()) throw SequenceFileError("sequence file: no frames to write");
  const UsImage& first = frames.front().frame.image;
  if (first.width <= 0 || first.height <= 0 ||
      first.pixels.size() != static_cast<std::size_t>(first.width) * first.height) {
    throw SequenceFileError("sequence file: frame 0 has width " + std::to_string(first.width) +
                            ", height " + std::to_string(first.height) + " and " +
                            std::to_string(first.pixels.size()) + " pixels");
  }
  if (!(first.spacing_x_m > 0.0) || !(first.spacing_y_m > 0.0)) {
    throw SequenceFileError("sequence file: frame 0 spacing " + number(first.spacing_x_m) + " " +
                            number(first.spacing_y_m) + " m is not positive");
  }
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const UsImage& image = frames[i].frame.image;
    if (image.width != first.width || image.height != first.height ||
        image.pixels.size() != first.pixels.size() || image.spacing_x_m != first.spacing_x_m ||
        image.spacing_y_m != first.spacing_y_m) {
      throw SequenceFileError(
          "sequence file: frame " + std::to_string(i) + " is " + std::to_string(image.width) +
          " x " + std::to_string(image.height) + " at " + number(image.spacing_x_m) + " x " +
          number(image.spacing_y_m) + " m, frame 0 is " + std::to_string(first.width) + " x " +
          std::to_string(first.height) + " at " + number(first.spacing_x_m) + " x " +
          number(first.spacing_y_m) + " m");
    }
  }
}

}  // namespace

void writeSequenceMha(const std::filesystem::path& path, const std::vector<RecordedFrame>& frames) {
  checkGeometry(frames);
  const UsImage& geometry = frames.front().frame.image;
  const double sx_mm = geometry.spacing_x_m * kMmPerM;
  const double sy_mm = geometry.spacing_y_m * kMmPerM;

  std::ostringstream header;
  header << "ObjectType = Image\n"
         << "NDims = 3\n"
         << "AnatomicalOrientation = RAI\n"
         << "BinaryData = True\n"
         << "BinaryDataByteOrderMSB = False\n"
         << "CenterOfRotation = 0 0 0\n"
         << "CompressedData = False\n"
         << "DimSize = " << geometry.width << " " << geometry.height << " " << frames.size() << "\n"
         << "ElementNumberOfChannels = 1\n"
         << "ElementSpacing = 1 1 1\n"
         << "ElementType = MET_UCHAR\n"
         << "Kinds = domain domain list\n"
         << "Offset = 0 0 0\n"
         << "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"
         << "UltrasoundImageOrientation = MF\n"
         << "UltrasoundImageType = BRIGHTNESS\n"
         << "PixelSpacingMm = " << number(sx_mm) << " " << number(sy_mm) << "\n";
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const RecordedFrame& recorded = frames[i];
    const TrackedUsFrame& frame = recorded.frame;
    const char* status = frame.pose_valid ? "OK" : "INVALID";
    // Pixels to millimetres: scale the image axes by the spacing, the translation to mm.
    Eigen::Matrix4d image_to_reference = Eigen::Matrix4d::Identity();
    if (frame.pose_valid) {
      image_to_reference.block<3, 1>(0, 0) = frame.base_T_image.linear().col(0) * sx_mm;
      image_to_reference.block<3, 1>(0, 1) = frame.base_T_image.linear().col(1) * sy_mm;
      image_to_reference.block<3, 1>(0, 2) = frame.base_T_image.linear().col(2);
      image_to_reference.block<3, 1>(0, 3) = frame.base_T_image.translation() * kMmPerM;
    }
    header << frameKey(i, "FrameNumber") << " = " << i << "\n"
           << frameKey(i, "Timestamp") << " = " << number(frame.timestamp_s) << "\n"
           << frameKey(i, "ImageStatus") << " = " << status << "\n"
           << frameKey(i, "ImageToReferenceTransform") << " =";
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) header << " " << number(image_to_reference(r, c));
    }
    header << "\n" << frameKey(i, "ImageToReferenceTransformStatus") << " = " << status << "\n";
    header << frameKey(i, "ForceTorque") << " =";
    for (double w : recorded.wrench) header << " " << number(w);
    header << "\n" << frameKey(i, "Rho") << " =";
    for (double r : recorded.rho) header << " " << number(r);
    header << "\n";
  }
  header << "ElementDataFile = LOCAL\n";

  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fail(path, "cannot be opened for writing");
  const std::string text = header.str();
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  for (const RecordedFrame& recorded : frames) {
    out.write(reinterpret_cast<const char*>(recorded.frame.image.pixels.data()),
              static_cast<std::streamsize>(recorded.frame.image.pixels.size()));
  }
  if (!out) fail(path, "write failed");
}

std::vector<RecordedFrame> readSequenceMha(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path, "cannot be opened");
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());

  std::map<std::string, std::string> fields;
  std::size_t position = 0;
  bool data_follows = false;
  while (position < content.size()) {
    const std::size_t newline = content.find('\n', position);
    const std::size_t line_end = newline == std::string::npos ? content.size() : newline;
    const std::string_view line(content.data() + position, line_end - position);
    position = line_end + 1;
    const std::size_t equals = line.find('=');
    if (equals == std::string_view::npos) {
      if (trim(line).empty()) continue;
      fail(path, "header line '" + std::string(line) + "' has no '='");
    }
    const std::string key = trim(line.substr(0, equals));
    const std::string value = trim(line.substr(equals + 1));
    if (key == "ElementDataFile") {
      if (value != "LOCAL") fail(path, "ElementDataFile = '" + value + "': only LOCAL is read");
      data_follows = true;
      break;
    }
    fields[key] = value;
  }
  if (!data_follows) fail(path, "no ElementDataFile = LOCAL line");

  const auto field = [&](const std::string& key) -> const std::string& {
    const auto it = fields.find(key);
    if (it == fields.end()) fail(path, "missing field " + key);
    return it->second;
  };
  const auto expect = [&](const std::string& key, const std::string& wanted) {
    const auto it = fields.find(key);
    if (it != fields.end() && it->second != wanted) {
      fail(path, key + " = '" + it->second + "', only '" + wanted + "' is read");
    }
  };
  if (field("NDims") != "3") fail(path, "NDims = '" + fields["NDims"] + "', expected 3");
  if (field("ElementType") != "MET_UCHAR") {
    fail(path, "ElementType = '" + fields["ElementType"] + "', only MET_UCHAR is read");
  }
  expect("CompressedData", "False");
  expect("ElementNumberOfChannels", "1");
  expect("BinaryData", "True");
  expect("UltrasoundImageType", "BRIGHTNESS");
  const std::vector<double> dims = numbers(path, "DimSize", field("DimSize"), 3);
  for (double d : dims) {
    if (d < 1 || d > 1e6 || d != static_cast<long>(d)) {
      fail(path, "DimSize = '" + fields["DimSize"] + "' is not three positive integers");
    }
  }
  const int width = static_cast<int>(dims[0]);
  const int height = static_cast<int>(dims[1]);
  const std::size_t count = static_cast<std::size_t>(dims[2]);
  const std::size_t frame_bytes = static_cast<std::size_t>(width) * height;
  if (content.size() - std::min(position, content.size()) < frame_bytes * count) {
    fail(path, "pixel data has " + std::to_string(content.size() - position) + " bytes, DimSize " +
                   fields["DimSize"] + " needs " + std::to_string(frame_bytes * count));
  }

  std::vector<RecordedFrame> frames(count);
  // Spacing: ours, else from the first valid transform's column norms (a PLUS-written file).
  double sx_mm = 0.0, sy_mm = 0.0;
  if (fields.count("PixelSpacingMm")) {
    const std::vector<double> s = numbers(path, "PixelSpacingMm", fields["PixelSpacingMm"], 2);
    sx_mm = s[0];
    sy_mm = s[1];
  }
  for (std::size_t i = 0; i < count; ++i) {
    RecordedFrame& recorded = frames[i];
    TrackedUsFrame& frame = recorded.frame;
    const std::string time_key = frameKey(i, "Timestamp");
    frame.timestamp_s = numbers(path, time_key, field(time_key), 1)[0];
    const std::string transform_key = frameKey(i, "ImageToReferenceTransform");
    const std::vector<double> m = numbers(path, transform_key, field(transform_key), 16);
    const Eigen::Matrix4d image_to_reference =
        Eigen::Map<const Eigen::Matrix<double, 4, 4, Eigen::RowMajor>>(m.data());
    std::string status = "OK";
    if (fields.count(frameKey(i, "ImageToReferenceTransformStatus"))) {
      status = fields[frameKey(i, "ImageToReferenceTransformStatus")];
    }
    if (fields.count(frameKey(i, "ImageStatus")) && fields[frameKey(i, "ImageStatus")] != "OK") {
      status = fields[frameKey(i, "ImageStatus")];
    }
    if (status != "OK" && status != "INVALID") {
      fail(path, frameKey(i, "ImageStatus") + " = '" + status + "', expected OK or INVALID");
    }
    frame.pose_valid = status == "OK";
    if (frame.pose_valid) {
      if (sx_mm <= 0.0) {
        sx_mm = image_to_reference.block<3, 1>(0, 0).norm();
        sy_mm = image_to_reference.block<3, 1>(0, 1).norm();
      }
      Eigen::Matrix3d rotation;
      rotation.col(0) = image_to_reference.block<3, 1>(0, 0) / sx_mm;
      rotation.col(1) = image_to_reference.block<3, 1>(0, 1) / sy_mm;
      rotation.col(2) = image_to_reference.block<3, 1>(0, 2);
      if ((rotation.transpose() * rotation - Eigen::Matrix3d::Identity()).norm() > 1e-6) {
        fail(path, transform_key + " = '" + fields[transform_key] +
                       "' is not a rotation scaled by the pixel spacing " + number(sx_mm) + " " +
                       number(sy_mm) + " mm");
      }
      frame.base_T_image.linear() = rotation;
      frame.base_T_image.translation() = image_to_reference.block<3, 1>(0, 3) / kMmPerM;
    }
    if (fields.count(frameKey(i, "ForceTorque"))) {
      const std::vector<double> w =
          numbers(path, frameKey(i, "ForceTorque"), fields[frameKey(i, "ForceTorque")], 6);
      std::copy(w.begin(), w.end(), recorded.wrench.begin());
    }
    if (fields.count(frameKey(i, "Rho"))) {
      const std::vector<double> r =
          numbers(path, frameKey(i, "Rho"), fields[frameKey(i, "Rho")], 4);
      std::copy(r.begin(), r.end(), recorded.rho.begin());
    }
    frame.image.width = width;
    frame.image.height = height;
    const auto begin = content.begin() + static_cast<std::ptrdiff_t>(position + i * frame_bytes);
    frame.image.pixels.assign(begin, begin + static_cast<std::ptrdiff_t>(frame_bytes));
  }
  if (sx_mm <= 0.0) fail(path, "no PixelSpacingMm and no valid frame to take the spacing from");
  for (RecordedFrame& recorded : frames) {
    recorded.frame.image.spacing_x_m = sx_mm / kMmPerM;
    recorded.frame.image.spacing_y_m = sy_mm / kMmPerM;
  }
  return frames;
}

}  // namespace ius::ultrasound
