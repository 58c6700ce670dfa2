#include "sim/procedure/scan_figures.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace ius::procedure {

namespace {

struct Accumulator {
  double sum_d = 0.0, sum_d_tissue = 0.0, sum_angle = 0.0, sum_force = 0.0;
  PhaseFigures figures;
  bool has_previous = false;
  sim::TraceRow previous;

  void add(ClosedLoopRig& rig, const sim::TraceRow& row, const Eigen::Isometry3d& tcp) {
    const double d = rig.truthPoint(row.tcp).signed_distance - row.rho_desired[2];
    const double d_tissue = rig.tissuePoint(row.tcp).signed_distance - row.rho_desired[2];
    const Eigen::Vector3d normal = rig.faceAveragedTissueNormal(tcp);
    const double angle = std::acos(std::clamp(-row.tcp_axis.dot(normal), -1.0, 1.0));
    sum_d += d * d;
    sum_d_tissue += d_tissue * d_tissue;
    sum_angle += angle * angle;
    sum_force += row.force.dot(normal);
    if (has_previous) {
      figures.max_torque_step_nm =
          std::max(figures.max_torque_step_nm, (row.tau - previous.tau).cwiseAbs().maxCoeff());
      figures.path_m += (row.tcp - previous.tcp).norm();
    }
    previous = row;
    has_previous = true;
    ++figures.cycles;
  }

  PhaseFigures finish() {
    const double n = std::max(figures.cycles, 1);
    figures.d_error_rms_m = std::sqrt(sum_d / n);
    figures.d_tissue_error_rms_m = std::sqrt(sum_d_tissue / n);
    figures.alignment_rms_deg = std::sqrt(sum_angle / n) * 180.0 / M_PI;
    figures.mean_force_n = sum_force / n;
    return figures;
  }
};

// One cycle, and its trace row with the true TCP pose after it.
const sim::TraceRow& step(ClosedLoopRig& rig, Eigen::Isometry3d& tcp) {
  rig.loop().run(1);
  tcp = rig.plant().state().probe_tcp;
  return rig.loop().trace().back();
}

}  // namespace

ScanFigures holdAndRaster(ClosedLoopRig& rig, const ScanPlan& plan) {
  ScanFigures figures;
  auto& loop = rig.loop();
  const double period = loop.period();
  auto count = [&](const sim::TraceRow& row) { figures.safety_events += row.status != 0; };

  runtime::CommandResult result = rig.contact(plan.contact_distance_m);
  if (result.refusal != runtime::Refusal::kNone) {
    figures.error = "contact: " + runtime::describeCommandResult(result);
    return figures;
  }
  Eigen::Isometry3d tcp;
  const std::int64_t max_cycles = std::llround(4.0 / period);
  for (std::int64_t c = 0; c < max_cycles && !rig.setpoints().idle(); ++c) count(step(rig, tcp));
  const std::int64_t settle = std::llround(plan.hold_settle_s / period);
  const std::int64_t window = std::llround(plan.hold_window_s / period);
  Accumulator hold;
  for (std::int64_t c = 0; c < settle + window; ++c) {
    const sim::TraceRow& row = step(rig, tcp);
    count(row);
    if (c >= settle) hold.add(rig, row, tcp);
  }
  figures.hold = hold.finish();
  loop.clearTrace();

  runtime::RasterPattern raster;
  raster.s1_start_m = rig.start()[0];
  raster.s2_start_m = rig.start()[1];
  raster.length_m = plan.length_m;
  raster.width_m = plan.width_m;
  raster.spacing_m = plan.spacing_m;
  raster.speed_m_s = plan.speed_m_s;
  result = rig.raster(raster);
  if (result.refusal != runtime::Refusal::kNone) {
    figures.error = "raster: " + runtime::describeCommandResult(result);
    return figures;
  }
  Accumulator scan;
  const std::int64_t max_raster = std::llround(10.0 / period);
  for (std::int64_t c = 0; c < max_raster && !rig.setpoints().idle(); ++c) {
    const sim::TraceRow& row = step(rig, tcp);
    count(row);
    scan.add(rig, row, tcp);
  }
  figures.raster = scan.finish();
  return figures;
}

}  // namespace ius::procedure
