#include "apps/control/mesh_ingest.hpp"

#include <chrono>
#include <cstdio>
#include <optional>

#include "ipc/mesh_channel.hpp"

namespace ius::apps {

MeshIngest::MeshIngest(std::string shm_name, MeshIngestHooks hooks, double max_distance_change_m)
    : shm_name_(std::move(shm_name)),
      hooks_(std::move(hooks)),
      max_distance_change_m_(max_distance_change_m) {}

MeshIngest::~MeshIngest() {
  stop();
}

void MeshIngest::start() {
  running_.store(true);
  thread_ = std::thread([this] { run(); });
}

void MeshIngest::stop() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
}

void MeshIngest::run() {
  std::optional<ipc::MeshReader> reader;
  std::shared_ptr<const geometry::TriangleMesh> current;
  std::shared_ptr<const geometry::TriangleMesh> pending;  // accepted, waiting for a safe swap
  std::string last_open_error;
  while (running_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    if (!reader) {
      try {
        reader.emplace(shm_name_);
        std::fprintf(stderr, "ius-control: mesh channel '%s' opened\n", shm_name_.c_str());
      } catch (const std::exception& error) {
        if (error.what() != last_open_error) {  // say it once, not every 20 ms
          last_open_error = error.what();
          std::fprintf(stderr, "ius-control: waiting for mesh channel: %s\n", error.what());
        }
        continue;
      }
    }
    const ipc::MeshPollResult result = reader->poll();
    if (result.status == ipc::MeshPollStatus::kRejected) {
      rejected_.fetch_add(1);
      std::fprintf(stderr, "ius-control: %s; keeping mesh version %llu\n", result.error.c_str(),
                   static_cast<unsigned long long>(reader->lastGoodVersion()));
    } else if (result.status == ipc::MeshPollStatus::kAccepted) {
      pending = std::make_shared<const geometry::TriangleMesh>(*reader->lastGood());
    }
    if (!pending) continue;
    ipc::MeshSwapInput input;
    input.has_current_mesh = current != nullptr;
    input.in_contact = hooks_.in_contact ? hooks_.in_contact() : false;
    input.max_distance_change_m = max_distance_change_m_;
    if (hooks_.distance_to && current) input.distance_current_m = hooks_.distance_to(*current);
    if (hooks_.distance_to) input.distance_candidate_m = hooks_.distance_to(*pending);
    const ipc::MeshSwapDecision decision = ipc::decideMeshSwap(input);
    if (!decision.swap) continue;  // retried on the next poll
    if (hooks_.swap_in) hooks_.swap_in(pending);
    current = std::move(pending);
    pending.reset();
    swapped_.fetch_add(1);
  }
}

}  // namespace ius::apps
