#pragma once
// Splits [0, count) into contiguous chunks over a few threads (perception runs outside RT).
#include <algorithm>
#include <thread>
#include <vector>

namespace ius::perception {

template <typename Body>
void parallelFor(int count, int threads, const Body& body) {
  threads = std::max(1, std::min(threads, count));
  if (threads == 1) {
    body(0, count);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(static_cast<size_t>(threads - 1));
  const int chunk = (count + threads - 1) / threads;
  for (int t = 1; t < threads; ++t) {
    const int begin = t * chunk;
    const int end = std::min(count, begin + chunk);
    if (begin < end) workers.emplace_back([&body, begin, end] { body(begin, end); });
  }
  body(0, std::min(count, chunk));
  for (auto& w : workers) w.join();
}

}  // namespace ius::perception

#include <atomic>

namespace ius::perception {

// Like parallelFor, but threads take `grain`-sized chunks from a shared counter (uneven work).
template <typename Body>
void parallelForDynamic(int count, int threads, int grain, const Body& body) {
  std::atomic<int> next{0};
  auto worker = [&] {
    for (;;) {
      const int begin = next.fetch_add(grain);
      if (begin >= count) return;
      body(begin, std::min(count, begin + grain));
    }
  };
  threads = std::max(1, threads);
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(worker);
  worker();
  for (auto& w : workers) w.join();
}

}  // namespace ius::perception
