// The whole RT control step on the ~100k-triangle brain dome, as ius-control runs it:
// ControlCore::step (core::ControlCore: the setpoint generator, FK, J, g, M, the surface query at
// the TCP, rho, J_rho and the law, the F/T tool-gravity compensation and the safety monitor), in
// surface impedance after a reset and a verified tare. The arm sweeps over the dome a few
// millimetres above it, as during an approach and scan.
// KDL's kinematics step (kdl_step_ns_median's) is timed on the same thread in alternating blocks
// of cycles, so that the ratio the issue asks for sees the same machine load on both sides.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include <sys/mman.h>

#include "bench/bench_registry.hpp"
#include "control/controller/controller.hpp"
#include "control/core/control_core.hpp"
#include "control/model/model_builder.hpp"
#include "control/runtime/command.hpp"
#include "control/runtime/command_result.hpp"
#include "control/runtime/rt_thread.hpp"
#include "control/safety/safety_monitor.hpp"
#include "control/surface/board_build_params.hpp"
#include "control/surface/closest_point.hpp"
#include "geometry/brain_dome.hpp"
#include "support/alloc_counter.hpp"
#include "support/kdl_reference.hpp"

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

IUS_BENCH(control_step) {
  const ius::model::Model robot = ius::model::buildModel(context.board);
  const ius::controller::ControllerModel cm =
      ius::controller::makeControllerModel(context.board, robot);
  ius::controller::ControllerData cd;
  ius::controller::initControllerData(cm, cd);

  // The dome under the TCP of the posture, its top 5 mm below the probe face.
  ius::controller::updateKinematics(cm, cd, cm.posture);
  const Eigen::Vector3d tcp = cd.tcp_pose.translation;
  ius::geometry::BrainDomeParams params;
  params.rings = 129;  // ~100k triangles
  ius::geometry::TriangleMesh mesh = ius::geometry::BrainDome(params).mesh();
  const Eigen::Vector3d offset(tcp.x(), tcp.y(), tcp.z() - params.height - 0.005);
  for (auto& v : mesh.vertices) v += offset;
  const std::size_t triangles = mesh.triangles.size();
  const ius::surface::SurfaceBuildParams build = ius::surface::buildParamsFromBoard(
      context.board, offset + Eigen::Vector3d(0, 0, params.height));
  const ius::surface::SurfaceBuildResult surface = ius::surface::buildSurfaceModel(mesh, build);
  if (!surface.ok()) {
    std::fprintf(stderr, "# control_step: surface build failed: %s\n", surface.error.c_str());
    return;
  }
  std::fprintf(stderr, "# control_step: dome with %zu triangles\n", triangles);
  ius::surface::QueryScratch scratch;
  ius::surface::SurfacePoint point;

  // The control core over the dome, in the state ius-control is in during a scan: reset, the
  // F/T tare verified above the surface, then surface impedance 2 mm above it.
  ius::surface::SurfaceSlot slot;
  slot.publish(surface.model);
  ius::core::ControlCore core(context.board, &slot);
  ius::ipc::RobotStateSample sample;
  ius::core::CoreOutput core_output;
  auto coreInput = [&](int cycle, const ius::model::JointVector& q,
                       const ius::model::JointVector& qdot) {
    const double t = 1.0 + cycle * cm.period_s;
    for (int i = 0; i < 7; ++i) {
      sample.q[i] = q[i];
      sample.qdot[i] = qdot[i];
    }
    sample.wrench = {0.0, 0.0, 0.5, 0.0, 0.0, 0.0};
    ius::core::CoreInput in;
    in.cycle = cycle;
    in.time_s = t;
    in.state = &sample;
    in.joints_ok = in.drives_enabled = in.ft_expected = in.ft_valid = true;
    in.joints_stamp_s = in.joints_newest_stamp_s = in.ft_stamp_s = in.command_stamp_s = t;
    return in;
  };
  auto command = [](ius::runtime::CommandType type, double d = 0.0) {
    ius::runtime::Command c;
    c.type = type;
    c.distance_m = d;
    return c;
  };
  // Into surface impedance (again after a stop the synthetic sweep may trip): reset, hold, contact.
  auto enterSurfaceMode = [&](int& cycle) {
    for (int k = 0; k < 5; ++k, ++cycle) {  // feedback first: a reset needs it
      core.step(coreInput(cycle, cm.posture, ius::model::JointVector::Zero()), core_output);
    }
    core.apply(command(ius::runtime::CommandType::kReset));
    for (int k = 0; k < 50; ++k, ++cycle) {
      core.step(coreInput(cycle, cm.posture, ius::model::JointVector::Zero()), core_output);
    }
    ius::runtime::CommandResult ignored;
    core.takeDeferredResult(ignored);
    core.apply(command(ius::runtime::CommandType::kHold));
    return core.apply(command(ius::runtime::CommandType::kContact, 0.002)).result;
  };
  int setup_cycle = 0;
  const ius::runtime::CommandResult entered = enterSurfaceMode(setup_cycle);
  if (entered.refusal != ius::runtime::Refusal::kNone) {
    std::fprintf(stderr, "# control_step: the core did not enter surface impedance: %s\n",
                 ius::runtime::describeCommandResult(entered).c_str());
    return;
  }
  std::size_t surface_cycles = 0;

  const int cycles = 40000;
  constexpr int kBlock = 500;  // control cycles, then as many KDL steps, alternately
  ius::testing::KdlReference kdl(context.board, "probe_tcp");
  std::vector<double> ns, kdl_ns, fixed_ns;
  ns.reserve(cycles);
  kdl_ns.reserve(cycles);
  fixed_ns.reserve(cycles);
  std::size_t allocations = 0;
  // On the thread the step runs on in ius-control: SCHED_FIFO at the board's priority on its
  // CPU, memory locked (each refused setting is a warning, and the figures say so).
  const std::string lock_warning = ius::runtime::lockProcessMemory();
  if (!lock_warning.empty()) std::fprintf(stderr, "# control_step: %s\n", lock_warning.c_str());
  ius::runtime::RtThreadConfig rt;
  rt.name = "ius-bench-step";
  rt.cpu = context.board.control.rt_cpu;
  rt.priority = context.board.control.rt_priority;
  // A slow sweep: +-0.1 rad on joint 1 and +-0.05 rad on joints 3 and 4 move the TCP across the
  // dome's folds.
  auto sweep = [&](int cycle) {
    const double t = cycle * cm.period_s;
    ius::model::JointVector q = cm.posture;
    q(0) += 0.1 * std::sin(0.7 * t);
    q(2) += 0.05 * std::sin(1.3 * t);
    q(3) += 0.05 * std::sin(0.9 * t);
    return q;
  };
  ius::runtime::RtThread thread(rt, [&] {
    for (int cycle = 0; cycle < cycles; ++cycle) {
      const double t = cycle * cm.period_s;
      const ius::model::JointVector q = sweep(cycle);
      ius::model::JointVector qdot = ius::model::JointVector::Zero();
      qdot(0) = 0.07 * std::cos(0.7 * t);

      const ius::core::CoreInput in = coreInput(setup_cycle + cycle, q, qdot);
      ius::testing::AllocationCounter counter;
      const auto start = Clock::now();
      core.step(in, core_output);
      const auto end = Clock::now();
      allocations += counter.count();
      ius::bench::doNotOptimize(core_output.tau);
      ns.push_back(static_cast<double>(
          std::chrono::duration_cast<std::chrono::nanoseconds>(end - start).count()));
      surface_cycles += core.mode() == ius::runtime::CommandType::kContact &&
                        core.safetyData().state == ius::safety::SafetyState::kNormal;
      // The bench measures cost, not safety: a latched stop is reset and the scan resumed.
      if (core.safetyData().state != ius::safety::SafetyState::kNormal) {
        int resume = setup_cycle + cycle + 1;
        enterSurfaceMode(resume);
      }
      if ((cycle + 1) % kBlock == 0) {
        for (int k = cycle + 1 - kBlock; k <= cycle; ++k) {
          const auto kdl_start = Clock::now();
          kdl.step(sweep(k));
          const auto kdl_end = Clock::now();
          kdl_ns.push_back(static_cast<double>(
              std::chrono::duration_cast<std::chrono::nanoseconds>(kdl_end - kdl_start).count()));
        }
      }
    }
    // The machine's own tail for this much work: a fixed chain of arithmetic (no memory, no
    // branches that depend on data) as long as the step's median, timed the same way. Where its
    // p99.9 matches the step's, the step's tail is the host's (interrupts, a hypervisor), not
    // the algorithm's.
    std::vector<double> sorted = ns;
    const double step_median = ius::bench::median(sorted);
    auto fixedWork = [](int length) {
      double x = 1.0;
      for (int i = 0; i < length; ++i) x = x * 0.999999 + 1e-9;
      ius::bench::doNotOptimize(x);
    };
    int length = 64;
    for (int attempt = 0; attempt < 24; ++attempt) {
      std::vector<double> trial;
      for (int k = 0; k < 200; ++k) {
        const auto start = Clock::now();
        fixedWork(length);
        const auto end = Clock::now();
        trial.push_back(std::chrono::duration<double, std::nano>(end - start).count());
      }
      const double trial_median = ius::bench::median(trial);
      if (trial_median >= step_median) break;
      length = static_cast<int>(length * std::max(1.05, std::min(2.0, step_median / trial_median)));
    }
    for (int k = 0; k < cycles; ++k) {
      const auto start = Clock::now();
      fixedWork(length);
      const auto end = Clock::now();
      fixed_ns.push_back(std::chrono::duration<double, std::nano>(end - start).count());
    }
  });
  thread.join();
  ius::runtime::printRtWarnings(thread.report());
  ::munlockall();
  ius::bench::report("control_step_ns_median", ius::bench::median(ns), "ns");
  ius::bench::report("control_step_ns_p999", ius::bench::percentile(ns, 0.999), "ns");
  ius::bench::report("control_step_allocs", static_cast<double>(allocations), "count");
  ius::bench::report("control_step_surface_share",
                     static_cast<double>(surface_cycles) / static_cast<double>(cycles), "ratio");
  ius::bench::report("control_step_fixed_work_ns_median", ius::bench::median(fixed_ns), "ns");
  ius::bench::report("control_step_fixed_work_ns_p999", ius::bench::percentile(fixed_ns, 0.999),
                     "ns");
  const double kdl_median = ius::bench::median(kdl_ns);
  ius::bench::report("control_step_kdl_step_ns_median", kdl_median, "ns");
  ius::bench::report("control_step_vs_kdl_step_ratio", ius::bench::median(ns) / kdl_median, "x");
}
