// `ius run` as a lab runs it (issue 13): the whole procedure on the simulated board as processes
// (ius run, ius-sim, ius-control, ius-perception), with an OpenIGTLink client connected over
// loopback as 3D Slicer's OpenIGTLinkIF would be. The run must end every phase `ok`, write the
// run folder (docs/run-folder.md) and the report, print its figures as `name value unit` lines,
// and stream the probe TRANSFORM, the ultrasound IMAGE and the mesh POLYDATA live. Then the scan
// phase group again on the same folder, twice: the two telemetry files are byte-identical (the
// commands are stamped in simulated time through the gate, whatever the machine's load).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>

#include "orchestrator/process.hpp"
#include "orchestrator/run/run_record.hpp"
#include "orchestrator/scratch_space.hpp"

namespace {

namespace fs = std::filesystem;
using ius::orchestrator::ChildProcess;

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

int freePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0);
  socklen_t length = sizeof(address);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

// A minimal OpenIGTLink reader: connects (retrying until the server is up), reads whole messages
// (58-byte header: version, type name 12 bytes, device name 20, timestamp, body size, CRC) and
// counts them by type until stopped.
class IgtlCounter {
 public:
  explicit IgtlCounter(int port) : thread_([this, port] { run(port); }) {}
  ~IgtlCounter() {
    stop_ = true;
    thread_.join();
  }
  std::map<std::string, int> counts() {
    std::lock_guard<std::mutex> lock(mutex_);
    return counts_;
  }
  std::map<std::string, std::string> devices() {
    std::lock_guard<std::mutex> lock(mutex_);
    return devices_;
  }

 private:
  bool readAll(int fd, char* data, std::size_t size) {
    std::size_t got = 0;
    while (got < size && !stop_) {
      const ssize_t n = ::recv(fd, data + got, size - got, 0);
      if (n <= 0) {
        if (n < 0 && errno == EAGAIN) continue;
        return false;
      }
      got += static_cast<std::size_t>(n);
    }
    return got == size;
  }

  void run(int port) {
    int fd = -1;
    while (!stop_) {
      fd = ::socket(AF_INET, SOCK_STREAM, 0);
      timeval timeout{0, 200000};
      ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof(timeout));
      sockaddr_in address{};
      address.sin_family = AF_INET;
      address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      address.sin_port = htons(static_cast<std::uint16_t>(port));
      if (::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0) break;
      ::close(fd);
      fd = -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    char header[58];
    std::string body;
    while (!stop_ && fd >= 0 && readAll(fd, header, sizeof(header))) {
      std::uint64_t size = 0;
      for (int i = 0; i < 8; ++i) size = (size << 8) | static_cast<unsigned char>(header[42 + i]);
      body.resize(size);
      if (!readAll(fd, body.data(), size)) break;
      const std::string type(header + 2, strnlen(header + 2, 12));
      const std::string device(header + 14, strnlen(header + 14, 20));
      std::lock_guard<std::mutex> lock(mutex_);
      ++counts_[type];
      devices_[type] = device;
    }
    if (fd >= 0) ::close(fd);
  }

  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::map<std::string, int> counts_;
  std::map<std::string, std::string> devices_;
  std::thread thread_;
};

int runIus(const std::vector<std::string>& args, const fs::path& log_dir, const std::string& tag) {
  std::vector<std::string> command{IUS_RUN_BIN, "run", "--board", IUS_SIM_BOARD};
  command.insert(command.end(), args.begin(), args.end());
  ChildProcess run = ChildProcess::spawn(command, (log_dir / (tag + ".out")).string(),
                                         (log_dir / (tag + ".err")).string());
  const auto code = run.wait(900.0);
  INFO(tag << " stdout: " << slurp(log_dir / (tag + ".out")));
  INFO(tag << " stderr: " << slurp(log_dir / (tag + ".err")));
  REQUIRE(code.has_value());
  return *code;
}

}  // namespace

TEST_CASE(
    "ius run: the whole procedure on the sim board writes the run folder and streams to Slicer") {
  ius::orchestrator::ScratchSpace scratch("ius-run-test");
  const fs::path run_dir = fs::path(scratch.dir()) / "run";
  const int port = freePort();
  std::map<std::string, int> counts;
  std::map<std::string, std::string> devices;
  int code = 0;
  {
    IgtlCounter slicer(port);
    code = runIus({"--out", run_dir.string(), "--igtl-port", std::to_string(port), "--seed", "3"},
                  scratch.dir(), "full");
    counts = slicer.counts();
    devices = slicer.devices();
  }
  const std::string out = slurp(fs::path(scratch.dir()) / "full.out");
  INFO("ius run stdout: " << out);
  const ius::orchestrator::RunRecord record = ius::orchestrator::readRunJson(run_dir / "run.json");
  for (const char* phase : {"reset", "localise", "reconstruct", "publish", "approach", "contact",
                            "scan", "retract", "park"}) {
    const ius::orchestrator::PhaseRecord* p = record.phase(phase);
    INFO("phase " << phase);
    REQUIRE(p != nullptr);
    CHECK(p->status == ius::orchestrator::PhaseStatus::kOk);
    CHECK(p->sim_end_s >= p->sim_start_s);
  }
  for (const char* file :
       {"board/board.yaml", "mesh.ply", "plane.json", "perception.txt", "telemetry.csv",
        "safety_events.csv", "us/frames.csv", "us/sequence.mha", "us/volume.nrrd", "coverage.pgm",
        "coverage.json", "report.html", "run.log"}) {
    INFO("run folder file " << file);
    CHECK(fs::is_regular_file(run_dir / file));
  }
  CHECK(slurp(run_dir / "us/volume.nrrd").rfind("NRRD", 0) == 0);
  CHECK(slurp(run_dir / "report.html").find("demo_coverage_pct") != std::string::npos);
  // Every figure the issue names is printed as `name value unit`; their bounds decide the exit.
  for (const char* figure : {"demo_max_force_n", "demo_contact_force_n", "demo_d_rms_mm",
                             "demo_normal_err_deg_rms", "demo_coverage_pct", "demo_mesh_rms_mm",
                             "demo_inclusion_centroid_error_mm_max", "demo_wall_s", "demo_sim_s"}) {
    INFO("figure " << figure);
    CHECK(out.find(std::string("\n") + figure + " ") != std::string::npos);
  }
  CHECK(code == (record.allFiguresOk() ? 0 : 1));
  // Every bound holds but the wall time's, which is measured on a shared machine (the run is
  // deterministic in simulated time) and never asserted in a test, only reported.
  for (const ius::orchestrator::FigureRecord& f : record.figures) {
    INFO(f.name << " " << f.value << " " << f.unit << " bound " << f.boundText());
    if (f.name == "demo_wall_s") {
      CHECK_NOFAIL(f.ok());
    } else {
      CHECK(f.ok());
    }
  }
  // Live streaming: the probe pose and the images during contact and scan, the mesh once.
  CHECK(counts["TRANSFORM"] > 100);
  CHECK(counts["IMAGE"] > 100);
  CHECK(counts["POLYDATA"] >= 1);
  CHECK(devices["TRANSFORM"] == "Probe");
  CHECK(devices["IMAGE"] == "Image");
  CHECK(devices["POLYDATA"] == "Mesh");

  // The scan phase group again on the same folder, twice: bit-identical telemetry.
  const fs::path first = fs::path(scratch.dir()) / "telemetry.first.csv";
  runIus({"--out", run_dir.string(), "--phase", "scan", "--igtl-port", "-1"}, scratch.dir(),
         "scan1");
  fs::copy_file(run_dir / "telemetry.csv", first);
  runIus({"--out", run_dir.string(), "--phase", "scan", "--igtl-port", "-1"}, scratch.dir(),
         "scan2");
  const std::string a = slurp(first), b = slurp(run_dir / "telemetry.csv");
  CHECK(a.size() > 100000);
  CHECK(a == b);
}
