#pragma once
// `ius run`: the automated iUS procedure of the paper, end to end, as the lab runs it. On the
// simulated board it starts ius-sim (plant, drive and F/T emulators, the simulated clock held
// at a gate) and ius-control (lockstep), then, phase by phase:
//   localise    ius-perception moves the camera to its survey pose through ius-control and
//               finds the ArUco plane;
//   reconstruct it orbits about the plane's normal (45 deg, 0.30 m), each frame posed from the
//               robot-state channel at its time, and fuses the mesh;
//   publish     it publishes the mesh; ius-control checks it, builds its surface and takes it
//               into the RT loop (the scan runs on this perceived mesh, never the ground truth);
//   approach    the probe moves over the scan pattern's first point, out of contact;
//   contact     image-guided contact: d_d goes down one step per ultrasound image until the
//               image's central echo fraction reaches the board's threshold (or the force or
//               depth limit ends it: a failure);
//   scan        the pattern (coverage or raster over the chart region) in contact, every frame
//               tracked and recorded;
//   retract     the probe lifts off the surface;
//   park        the arm returns to the board's posture and holds.
// Then the tracked sequence is compounded into a volume, the figures are measured against the
// phantom's ground truth, and the report is written. Commands and waits are stamped in
// simulated time (the gate), so a run is the same for a seed however loaded the machine is.
// A failed phase ends the robot in a safe state (retract if in contact, park, hold) and the run
// exits non-zero, with the phase and the cause in the terminal, run.log and run.json.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace ius::orchestrator {

struct ProcedureOptions {
  std::string board_dir;
  std::filesystem::path run_dir;  // created if missing
  std::string sim_binary, control_binary, perception_binary;
  std::string report_script;  // tools/report/ius-report ("": no report)
  std::string command_line;
  std::uint64_t seed = 1;
  // all | perception (localise, reconstruct, publish) | scan (approach .. park, on the run
  // folder's mesh.ply) | report (the report of an existing run); a phase name selects its group.
  std::string phase = "all";
  std::string region;       // "rect:..." or "poly:..."; empty: the board's scan.pattern
  std::string pattern;      // coverage | raster; empty: the board's
  double overlap = -1.0;    // < 0: the board's
  double speed_m_s = -1.0;  // < 0: the board's
  int views = 12;
  int igtl_port = 18944;  // OpenIGTLink server; < 0: none
  bool terminal = false;  // redraw progress in place
};

// Returns the exit code: 0 when every phase ran and every figure is within its bound.
int runProcedure(const ProcedureOptions& options, std::FILE* out);

}  // namespace ius::orchestrator
