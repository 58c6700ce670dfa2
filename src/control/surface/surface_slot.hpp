#pragma once
// Handover of SurfaceModels from the non-RT side (ingest) to the one RT reader, lock-free for
// the reader and without the RT thread ever freeing memory.
//
// Why not std::atomic<std::shared_ptr>: libstdc++ implements it with an internal lock, and the
// RT side dropping the last reference would run the model's destructor (free) in the RT loop.
// Instead the slot publishes a raw pointer while the non-RT side keeps every shared_ptr, and the
// RT reader announces the model it is using in a hazard pointer:
//   RT   acquire():  m = published; do { in_use = m; } while (m != (m = published));
//   non-RT publish(): old = published.exchange(new); retire old; free retired models != in_use.
// With sequentially consistent atomics, a retired model is freed only after the RT side has
// moved on from it: if the reader's re-check saw the old pointer, its hazard store precedes the
// writer's hazard load, so the writer keeps it. The RT loop retries only when a publish lands
// between its two loads (publishes are seconds apart), so acquire() is wait-free in practice.
// Exactly one RT reader per slot.
#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "control/surface/surface_model.hpp"

namespace ius::surface {

class SurfaceSlot {
 public:
  SurfaceSlot() = default;
  SurfaceSlot(const SurfaceSlot&) = delete;
  SurfaceSlot& operator=(const SurfaceSlot&) = delete;
  ~SurfaceSlot() = default;  // the RT reader must have stopped

  // Non-RT. Makes `model` the current one (null withdraws the surface); frees retired models
  // the RT reader no longer uses.
  void publish(std::shared_ptr<const SurfaceModel> model);
  // Non-RT. Frees retired models the RT reader no longer uses (call now and then).
  void collectRetired();
  // Non-RT. The current model, for non-RT users (simulator, logging).
  std::shared_ptr<const SurfaceModel> current() const;
  // Non-RT, for tests and diagnostics: retired models still waiting to be freed.
  std::size_t retiredCount() const;

  // RT. The current model (null if none), valid until this reader's next acquire() or release().
  const SurfaceModel* acquire() noexcept;
  // RT. Declares the reader holds no model (e.g. when stopping).
  void release() noexcept;

 private:
  void collectLocked();

  std::atomic<const SurfaceModel*> published_{nullptr};
  std::atomic<const SurfaceModel*> in_use_{nullptr};  // the RT reader's hazard pointer
  mutable std::mutex owners_mutex_;                   // non-RT side only
  std::shared_ptr<const SurfaceModel> current_;
  std::vector<std::shared_ptr<const SurfaceModel>> retired_;
};

}  // namespace ius::surface
