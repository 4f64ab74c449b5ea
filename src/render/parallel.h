#pragma once
// Per-pixel parallel loop over 16x16 tiles. Each pixel is computed by exactly one task from
// its own counter-based RNG streams, so results do not depend on the thread count.
#include <tbb/blocked_range2d.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdint>

namespace plc {

// What a pixel's work reports.
struct PixelCount {
  uint64_t rays = 0;
  uint64_t nonFinite = 0;
};

// body(x, y) returns its PixelCount; the totals are returned.
template <typename Body>
PixelCount parallelForPixels(int width, int height, const Body& body) {
  std::atomic<uint64_t> rays{0}, nonFinite{0};
  tbb::parallel_for(tbb::blocked_range2d<int>(0, height, 16, 0, width, 16), [&](const tbb::blocked_range2d<int>& r) {
    PixelCount local;
    for (int y = r.rows().begin(); y < r.rows().end(); ++y)
      for (int x = r.cols().begin(); x < r.cols().end(); ++x) {
        PixelCount c = body(x, y);
        local.rays += c.rays;
        local.nonFinite += c.nonFinite;
      }
    rays.fetch_add(local.rays, std::memory_order_relaxed);
    nonFinite.fetch_add(local.nonFinite, std::memory_order_relaxed);
  });
  return PixelCount{rays.load(), nonFinite.load()};
}

}  // namespace plc
