#include <atomic>
#include <catch2/catch.hpp>
#include <thread>

#include "control/surface/surface_slot.hpp"
#include "geometry/mesh_generators.hpp"
#include "support/alloc_counter.hpp"

using namespace ius;

namespace {
std::shared_ptr<const surface::SurfaceModel> smallModel() {
  geometry::PlaneParams plane;
  plane.divisions_x = plane.divisions_y = 2;
  auto result = surface::buildSurfaceModel(geometry::makePlane(plane));
  REQUIRE(result.ok());
  return result.model;
}
}  // namespace

TEST_CASE("slot: the RT side sees the published model and never frees it") {
  surface::SurfaceSlot slot;
  CHECK(slot.acquire() == nullptr);
  auto first = smallModel();
  std::weak_ptr<const surface::SurfaceModel> first_weak = first;
  slot.publish(std::move(first));
  const surface::SurfaceModel* seen = slot.acquire();
  REQUIRE(seen != nullptr);
  CHECK(seen == slot.current().get());

  // A new model arrives while the RT side still uses the first one: the first stays alive.
  slot.publish(smallModel());
  CHECK_FALSE(first_weak.expired());
  CHECK(slot.retiredCount() == 1);
  CHECK(seen->mesh.triangles.size() == 8);  // still readable

  // The RT side moves on (allocation-free); the next collection frees the first model, on the
  // non-RT side.
  const surface::SurfaceModel* now = nullptr;
  CHECK(testing::countAllocations([&] { now = slot.acquire(); }) == 0);
  CHECK(now == slot.current().get());
  CHECK(now != seen);
  slot.collectRetired();
  CHECK(first_weak.expired());
  CHECK(slot.retiredCount() == 0);

  slot.release();
  std::weak_ptr<const surface::SurfaceModel> second_weak = slot.current();
  slot.publish(nullptr);
  CHECK(second_weak.expired());  // released by the reader, so freed right away
  CHECK(slot.acquire() == nullptr);
}

TEST_CASE("slot: concurrent publishing while the RT reader reads (run under ASan)") {
  surface::SurfaceSlot slot;
  slot.publish(smallModel());
  std::atomic<bool> stop{false};
  std::atomic<long> reads{0};
  std::thread reader([&] {
    while (!stop.load()) {
      const surface::SurfaceModel* model = slot.acquire();
      // Touch the model's memory: a premature free is a use-after-free under ASan.
      if (model != nullptr && model->mesh.vertices.size() != 9) std::abort();
      reads.fetch_add(1);
    }
    slot.release();
  });
  for (int i = 0; i < 200; ++i) slot.publish(smallModel());
  while (reads.load() < 1000) std::this_thread::yield();
  stop.store(true);
  reader.join();
  slot.collectRetired();
  CHECK(slot.retiredCount() == 0);
}
