#pragma once
// What a live scan leaves in the run folder (docs/run-folder.md):
//   mesh.ply        the fused mesh, base frame, m (coloured when the camera gave colour);
//   plane.json      {"centre": [x,y,z], "normal": [x,y,z], "markers_used": [ids],
//                    "residual_m": r, "centre_error_m": e, "normal_error_deg": e}, the two
//                    errors only when the ground truth is known (sim);
//   perception.txt  the scan's report.
// Each writer returns nullopt on success, else an error naming the file.
#include <optional>
#include <string>

#include "perception/live/live_scan.hpp"

namespace ius::perception {

std::string planeJson(const LiveScanResult& result);
std::optional<std::string> writeLiveOutputs(const LiveScanResult& result, const std::string& dir,
                                            const std::string& extra_report = {});

}  // namespace ius::perception
