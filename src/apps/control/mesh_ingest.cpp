#include "apps/control/mesh_ingest.hpp"

#include <chrono>
#include <cstdio>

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
  thread_ = std::thread([this] {
    while (running_.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      step();
    }
  });
}

void MeshIngest::stop() {
  running_.store(false);
  if (thread_.joinable()) thread_.join();
}

std::string MeshIngest::lastError() const {
  const std::lock_guard<std::mutex> lock(error_mutex_);
  return last_error_;
}

void MeshIngest::sayOnce(const std::string& line) {
  if (line == last_status_line_) return;
  last_status_line_ = line;
  std::fprintf(stderr, "ius-control: %s\n", line.c_str());
}

void MeshIngest::reject(const std::string& reason) {
  rejected_.fetch_add(1);
  {
    const std::lock_guard<std::mutex> lock(error_mutex_);
    last_error_ = reason;
  }
  std::fprintf(stderr, "ius-control: %s; %s\n", reason.c_str(),
               current_ ? "keeping the current surface" : "no surface yet");
}

void MeshIngest::openOrReopen() {
  if (reader_) {
    const ipc::MeshChannelCheck check = reader_->checkChannel();
    if (check.state == ipc::MeshChannelState::kUnlinked) {
      sayOnce("mesh channel: " + check.detail + "; keeping the current surface");
      return;
    }
    if (check.state != ipc::MeshChannelState::kReplaced) return;
    try {
      reader_ = std::make_unique<ipc::MeshReader>(shm_name_);
    } catch (const std::exception& error) {  // the new writer is still setting it up
      sayOnce("mesh channel '" + shm_name_ + "' replaced, not ready yet: " + error.what());
      return;
    }
    reopened_.fetch_add(1);
    sayOnce("mesh channel '" + shm_name_ + "' reopened: a new writer (" + check.detail + ")");
    return;
  }
  try {
    reader_ = std::make_unique<ipc::MeshReader>(shm_name_);
  } catch (const std::exception& error) {
    sayOnce(std::string("waiting for mesh channel: ") + error.what());
    return;
  }
  sayOnce("mesh channel '" + shm_name_ + "' opened");
}

void MeshIngest::step() {
  openOrReopen();
  if (!reader_) return;
  const ipc::MeshPollResult result = reader_->poll();
  if (result.status == ipc::MeshPollStatus::kRejected) {
    reject(result.error);
  } else if (result.status == ipc::MeshPollStatus::kAccepted) {
    const geometry::TriangleMesh& mesh = *reader_->lastGood();
    const std::optional<std::string> implausible = hooks_.check ? hooks_.check(mesh) : std::nullopt;
    if (implausible) {
      // A pending (plausible) mesh stays pending: the newer one is the one that is wrong.
      reject("mesh version " + std::to_string(result.version) + " refused: " + *implausible);
    } else {
      pending_ = std::make_shared<const geometry::TriangleMesh>(mesh);
      pending_version_ = result.version;
    }
  }
  if (!pending_) return;

  ipc::MeshSwapInput input;
  input.has_current_mesh = current_ != nullptr;
  input.in_contact = hooks_.in_contact ? hooks_.in_contact() : false;
  input.max_distance_change_m = max_distance_change_m_;
  if (input.has_current_mesh && input.in_contact && hooks_.distance_to) {
    input.distance_current_m = hooks_.distance_to(*current_);
    input.distance_candidate_m = hooks_.distance_to(*pending_);
  }
  const ipc::MeshSwapDecision decision = ipc::decideMeshSwap(input);
  if (!decision.swap) return;  // retried on the next poll

  std::optional<std::string> refused;
  if (hooks_.try_swap_in) refused = hooks_.try_swap_in(*pending_);
  std::shared_ptr<const geometry::TriangleMesh> candidate = std::move(pending_);
  pending_.reset();
  if (refused) {
    reject("mesh version " + std::to_string(pending_version_) + " refused: " + *refused);
    return;
  }
  current_ = std::move(candidate);
  swapped_.fetch_add(1);
}

}  // namespace ius::apps
