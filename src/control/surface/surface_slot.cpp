#include "control/surface/surface_slot.hpp"

#include <algorithm>

namespace ius::surface {

void SurfaceSlot::publish(std::shared_ptr<const SurfaceModel> model) {
  std::lock_guard<std::mutex> lock(owners_mutex_);
  published_.store(model.get(), std::memory_order_seq_cst);
  if (current_) retired_.push_back(std::move(current_));
  current_ = std::move(model);
  collectLocked();
}

void SurfaceSlot::collectRetired() {
  std::lock_guard<std::mutex> lock(owners_mutex_);
  collectLocked();
}

void SurfaceSlot::collectLocked() {
  const SurfaceModel* used = in_use_.load(std::memory_order_seq_cst);
  retired_.erase(std::remove_if(retired_.begin(), retired_.end(),
                                [used](const auto& model) { return model.get() != used; }),
                 retired_.end());
}

std::shared_ptr<const SurfaceModel> SurfaceSlot::current() const {
  std::lock_guard<std::mutex> lock(owners_mutex_);
  return current_;
}

std::size_t SurfaceSlot::retiredCount() const {
  std::lock_guard<std::mutex> lock(owners_mutex_);
  return retired_.size();
}

const SurfaceModel* SurfaceSlot::acquire() noexcept {
  const SurfaceModel* model = published_.load(std::memory_order_seq_cst);
  while (true) {
    in_use_.store(model, std::memory_order_seq_cst);
    const SurfaceModel* again = published_.load(std::memory_order_seq_cst);
    if (again == model) return model;
    model = again;
  }
}

void SurfaceSlot::release() noexcept {
  in_use_.store(nullptr, std::memory_order_seq_cst);
}

}  // namespace ius::surface
