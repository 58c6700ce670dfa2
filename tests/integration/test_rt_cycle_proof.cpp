// Issue 11 item 7: the RT step's proof over the real cycle. ius-control's ControlLoop::run with
// its CAN I/O (CanRobotIo over the virtual buses), its control core and its lockstep trigger on
// the simulator's shared clock runs on its own thread, as in the process; this test's thread
// plays ius-sim (plant, CiA 402 drive and F/T emulators) and the operator. Over a scan with
// contact, a mesh swap and a safety stop it asserts:
//   - no heap allocation on the RT thread (every thread's allocations are counted and printed),
//     with the telemetry (every cycle's row and the safety events) going to its writer thread;
//   - no system call on the RT thread beyond sleeping on its clock (a seccomp filter on that
//     thread traps any other). Over virtual buses the CAN I/O is shared memory; on SocketCAN its
//     non-blocking read/write would join the allow-list.
// Its own executable: the guarded thread cannot end normally and is parked until the exit.
#include <catch2/catch.hpp>

#include <sys/syscall.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "apps/control/can_robot_io.hpp"
#include "apps/control/control_loop.hpp"
#include "apps/control/shared_clock_trigger.hpp"
#include "apps/control/telemetry_writer.hpp"
#include "control/model/model_builder.hpp"
#include "control/runtime/command_result.hpp"
#include "control/surface/board_build_params.hpp"
#include "drivers/can/shared_clock.hpp"
#include "drivers/can/virtual_bus.hpp"
#include "sim/bus_sim/bus_simulator.hpp"
#include "sim/bus_sim/phantom_scene.hpp"
#include "sim/plant/mesh_tissue.hpp"
#include "support/alloc_counter.hpp"
#include "support/syscall_guard.hpp"

using namespace ius;

namespace {

constexpr std::int64_t kStartNs = can::kNsPerS;

runtime::Command command(runtime::CommandType type, std::uint64_t sequence, double d = 0.0) {
  runtime::Command c;
  c.type = type;
  c.sequence = sequence;
  c.distance_m = d;
  return c;
}

}  // namespace

TEST_CASE("RT cycle: contact, a mesh swap and a stop with no allocation and no system call",
          "[rt_proof]") {
  board::Board board = board::loadBoard(std::string(IUS_BOARDS_DIR) + "/sim");
  board.plant->tissue.samples_length = 10;
  board.plant->tissue.samples_width = 3;
  const std::string prefix = "rtp" + std::to_string(::getpid()) + "_";
  const std::int64_t period_ns = 1000000;

  const sim::PhantomScene scene = sim::makeDomeScene(sim::defaultBaseTPhantom(), 40);
  surface::SurfaceBuildParams truth_build = surface::buildParamsFromBoard(board, scene.crown);
  truth_build.orientation_smoothing_m = 0.0;
  const auto truth = surface::buildSurfaceModel(scene.mesh, truth_build);
  REQUIRE(truth.ok());
  sim::MeshTissue tissue(truth.model);
  const auto controller_surface =
      surface::buildSurfaceModel(scene.mesh, surface::buildParamsFromBoard(board, scene.crown));
  const auto swapped_surface =
      surface::buildSurfaceModel(scene.mesh, surface::buildParamsFromBoard(board, scene.crown));
  REQUIRE(controller_surface.ok());
  REQUIRE(swapped_surface.ok());

  const model::Model robot = model::buildModel(board);
  model::JointVector posture;
  for (int i = 0; i < 7; ++i) posture[i] = board.gains.nullspace.posture[i];
  sim::BusSimOptions sim_options;
  sim_options.bus_prefix = prefix;
  sim_options.tissue = &tissue;
  sim_options.start_q =
      sim::postureAboveSurface(robot, *controller_surface.model, scene.crown, 0.005, posture);
  for (const board::Bus& bus : board.buses) {
    can::VirtualBusPort::unlink(sim::virtualBusName(bus, prefix));
  }
  can::SharedClock::unlink(prefix + "clock");
  can::SharedClock::unlink(prefix + "clock_done");
  can::SharedClock clock(prefix + "clock", kStartNs);
  can::SharedClock done(prefix + "clock_done", -1);
  sim::BusSimulator simulator(
      board, clock, [&clock](std::int64_t t) { clock.set(t); }, sim_options);

  apps::CanRobotIoOptions io_options;
  io_options.clock = &clock;
  io_options.bus_prefix = prefix;
  apps::CanRobotIo io(board, io_options);
  canopen::StartupStatus status = canopen::StartupStatus::kInProgress;
  for (int ms = 0; ms < 3000 && status == canopen::StartupStatus::kInProgress; ++ms) {
    status = io.startup();
    simulator.advance(period_ns);
  }
  REQUIRE(status == canopen::StartupStatus::kReady);

  surface::SurfaceSlot slot;
  slot.publish(controller_surface.model);
  core::ControlCore control_core(board, &slot);
  apps::SharedClockTrigger trigger(clock, done, period_ns);
  runtime::SpscRing<runtime::Command> commands(64);
  runtime::SpscRing<runtime::CommandResult> results(64);
  runtime::StopChannel stop;
  std::atomic<std::uint64_t> activity{0};
  runtime::CycleStatistics stats(period_ns);
  runtime::RingLogger logger(1u << 14);
  const std::string log_path = "/tmp/" + prefix + "rt.log";
  logger.start(log_path);
  ipc::RobotStateWriter state_writer("/" + prefix + "state");
  apps::OperatorLinks links;
  links.commands = &commands;
  links.results = &results;
  links.stop = &stop;
  links.client_activity = &activity;
  apps::ControlLoop loop(board, trigger, links, stats, logger, &state_writer, &io, &control_core);
  const std::string telemetry_dir = "/tmp/" + prefix + "telemetry";
  apps::TelemetryWriter telemetry(telemetry_dir);
  telemetry.start();
  loop.attachTelemetry(&telemetry, 1);

  testing::AllocationCensus census;
  std::atomic<long> rt_tid{0};
  std::atomic<bool> guarded{false};
  std::atomic<bool> loop_done{false};
  std::atomic<std::size_t> rt_before_loop{0}, rt_in_loop{0};
  std::thread rt([&] {
    rt_tid.store(static_cast<long>(::syscall(SYS_gettid)));
    guarded.store(testing::SyscallGuard::install(
        // Beyond sleeping on its clock: nanosleep, or the lockstep trigger's futex wait on the
        // shared clock.
        {SYS_clock_nanosleep, SYS_nanosleep, SYS_clock_gettime, SYS_gettimeofday, SYS_futex}));
    // The filter's set-up allocated; the loop is what is counted.
    rt_before_loop.store(census.allocationsOf(rt_tid.load()));
    loop.run();
    rt_in_loop.store(census.allocationsOf(rt_tid.load()) - rt_before_loop.load());
    loop_done.store(true);
    testing::SyscallGuard::parkForever();
  });
  rt.detach();

  // The simulator's side of the lockstep, and the operator on a timeline of simulated time.
  std::uint64_t sequence = 0;
  int replies_ok = 0;
  double force_in_contact = 0.0;
  bool swapped = false, stopped = false;
  const auto sim_time = [&] { return static_cast<double>(clock.nowNs() - kStartNs) * 1e-9; };
  while (sim_time() < 5.0) {
    const std::int64_t t = clock.nowNs();
    while (done.nowNs() < t) std::this_thread::sleep_for(std::chrono::microseconds(20));
    const double now = sim_time();
    const auto at = [&](double when) { return now >= when && now < when + 0.0005; };
    if (at(0.2)) commands.tryPush(command(runtime::CommandType::kReset, ++sequence));
    if (at(0.5)) commands.tryPush(command(runtime::CommandType::kHold, ++sequence));
    if (at(0.8)) commands.tryPush(command(runtime::CommandType::kContact, ++sequence, -0.004));
    if (at(3.0)) {
      force_in_contact = simulator.plant().state().contact.force.norm();
      slot.publish(swapped_surface.model);  // perception's new mesh
      swapped = true;
    }
    if (at(4.0)) {
      stop.request();
      stopped = true;
    }
    if (static_cast<int>(now * 1000.0) % 20 == 0) activity.fetch_add(1);  // the supervisor
    runtime::CommandResult result;
    while (results.tryPop(result)) {
      INFO(runtime::describeCommandResult(result));
      CHECK(result.refusal == runtime::Refusal::kNone);
      replies_ok += result.refusal == runtime::Refusal::kNone;
    }
    simulator.advance(period_ns);
  }
  trigger.requestStop();
  for (int i = 0; i < 1000 && !loop_done.load(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  REQUIRE(loop_done.load());
  logger.stop();
  const apps::TelemetryTotals telemetry_totals = telemetry.stop();

  REQUIRE(guarded.load());
  std::printf("RT cycle proof: %llu cycles; allocations by thread:",
              static_cast<unsigned long long>(loop.status().cycle.load()));
  for (int i = 0; i < census.threadCount(); ++i) {
    const auto e = census.entry(i);
    std::printf(" %ld%s=%zu", e.tid, e.tid == rt_tid.load() ? "(rt)" : "", e.allocations);
  }
  std::printf("; in the RT loop %zu; RT system calls trapped %zu\n", rt_in_loop.load(),
              testing::SyscallGuard::trapped());
  for (int i = 0; i < static_cast<int>(testing::SyscallGuard::trapped()) && i < 8; ++i) {
    std::printf("  trapped syscall %ld\n", testing::SyscallGuard::trappedNumber(i));
  }
  // What the cycle went through: contact, the swap, the operator's stop to torque off.
  CHECK(replies_ok == 3);
  CHECK(force_in_contact > 0.3);
  CHECK(swapped);
  CHECK(stopped);
  CHECK(control_core.safetyData().state == safety::SafetyState::kStop1);
  CHECK(control_core.safetyData().cause == safety::Watch::kOperatorStop);
  CHECK_FALSE(loop.status().torque_on.load());
  CHECK(loop.status().cycle.load() > 4000);
  // Every cycle's row was written or counted as dropped; the events are the reset and the stop.
  CHECK(telemetry_totals.rows_written + telemetry_totals.rows_dropped ==
        loop.status().cycle.load() + 1);
  CHECK(telemetry_totals.rows_written > 1000);
  CHECK(telemetry_totals.events_written + telemetry_totals.events_dropped >= 2);
  std::stringstream events;
  events << std::ifstream(telemetry_dir + "/safety_events.csv").rdbuf();
  CHECK(events.str().rfind(std::string(apps::kSafetyEventsHeader) + "\n", 0) == 0);
  CHECK(events.str().find(",operator_stop,") != std::string::npos);
  std::printf("RT cycle proof: telemetry rows %llu written, %llu dropped\n",
              static_cast<unsigned long long>(telemetry_totals.rows_written),
              static_cast<unsigned long long>(telemetry_totals.rows_dropped));
  // The proof.
  CHECK(rt_in_loop.load() == 0);
  CHECK(testing::SyscallGuard::trapped() == 0);

  for (const board::Bus& bus : board.buses) {
    can::VirtualBusPort::unlink(sim::virtualBusName(bus, prefix));
  }
  ::unlink(log_path.c_str());
  std::filesystem::remove_all(telemetry_dir);
}

// The two instruments can fail: each sees what it is there to see.
TEST_CASE("RT cycle proof instruments: the guard traps a call, the census counts by thread",
          "[rt_proof]") {
  const std::size_t trapped_before = testing::SyscallGuard::trapped();
  testing::AllocationCensus census;
  std::atomic<long> tid{0};
  std::atomic<long> result{0};
  std::atomic<bool> finished{false};
  std::atomic<std::size_t> counted{0};
  std::thread guarded([&] {
    tid.store(static_cast<long>(::syscall(SYS_gettid)));
    REQUIRE(testing::SyscallGuard::install({SYS_clock_nanosleep}));
    result.store(::syscall(SYS_getppid));  // outside the allow-list
    const std::size_t before = census.allocationsOf(tid.load());
    int* volatile allocated = new int(1);  // one allocation (volatile: not elided)
    delete allocated;
    counted.store(census.allocationsOf(tid.load()) - before);
    finished.store(true);
    testing::SyscallGuard::parkForever();
  });
  guarded.detach();
  for (int i = 0; i < 1000 && !finished.load(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  REQUIRE(finished.load());
  CHECK(result.load() == -1);
  CHECK(testing::SyscallGuard::trapped() == trapped_before + 1);
  CHECK(testing::SyscallGuard::trappedNumber(static_cast<int>(trapped_before)) == SYS_getppid);
  CHECK(counted.load() == 1);
}
