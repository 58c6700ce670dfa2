#include "perception/live/live_outputs.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "geometry/ply_io.hpp"

namespace ius::perception {
namespace {

std::string number(double v) {
  char text[40];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string vector3(const Eigen::Vector3d& v) {
  return "[" + number(v.x()) + ", " + number(v.y()) + ", " + number(v.z()) + "]";
}

std::optional<std::string> writeText(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) return "cannot write '" + path + "'";
  return std::nullopt;
}

}  // namespace

std::string planeJson(const LiveScanResult& r) {
  std::string ids;
  for (const auto& m : r.plane.markers) ids += (ids.empty() ? "" : ", ") + std::to_string(m.id);
  std::string json = "{\"centre\": " + vector3(r.plane.centre) +
                     ", \"normal\": " + vector3(r.plane.normal) + ", \"markers_used\": [" + ids +
                     "], \"residual_m\": " + number(r.plane.rms_residual_m);
  if (r.has_ground_truth) {
    json += ", \"centre_error_m\": " + number(r.centre_error_m) +
            ", \"normal_error_deg\": " + number(r.normal_error_deg);
  }
  return json + "}\n";
}

std::optional<std::string> writeLiveOutputs(const LiveScanResult& r, const std::string& dir,
                                            const std::string& extra_report) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return "cannot create '" + dir + "': " + ec.message();
  const std::string mesh_path = dir + "/mesh.ply";
  const auto mesh_error = r.mesh_rgb.empty() ? geometry::writePly(r.mesh, mesh_path)
                                             : writeColouredPly(r.mesh, r.mesh_rgb, mesh_path);
  if (mesh_error) return mesh_error;
  if (auto e = writeText(dir + "/plane.json", planeJson(r))) return e;
  return writeText(dir + "/perception.txt", r.report() + extra_report);
}

}  // namespace ius::perception
