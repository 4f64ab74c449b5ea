#pragma once
// Per-pixel parallel loop over 16x16 tiles. Each pixel is computed by exactly one task from
// its own counter-based RNG streams, so results do not depend on the thread count.
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdint>

namespace plc {

// body(x, y) returns the number of rays it traced; the total is returned.
template <typename Body>
uint64_t parallelForPixels(int width, int height, const Body& body) {
  std::atomic<uint64_t> rays{0};
  tbb::parallel_for(tbb::blocked_range2d<int>(0, height, 16, 0, width, 16), [&](const tbb::blocked_range2d<int>& r) {
    uint64_t local = 0;
    for (int y = r.rows().begin(); y < r.rows().end(); ++y)
      for (int x = r.cols().begin(); x < r.cols().end(); ++x) local += body(x, y);
    rays.fetch_add(local, std::memory_order_relaxed);
  });
  return rays.load();
}

}  // namespace plc
