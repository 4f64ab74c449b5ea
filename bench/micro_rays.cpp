// Ray throughput on the blinds scene: closest-hit and occlusion rays per second, at 1 and 2
// threads. The rays are the ones a renderer traces there: camera rays and cosine-weighted
// bounce rays leaving random surface points.
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <vector>

#include "accel/tracer.h"
#include "scene/scene_loader.h"
#include "scene_rays.h"

namespace plc {
namespace {

struct RayScene {
  Scene scene;
  std::unique_ptr<Tracer> tracer;
  std::vector<Ray> rays;
};

RayScene& blinds() {
  static RayScene* rs = [] {
    auto* r = new RayScene;
    r->scene = loadScene(std::string(PLC_SOURCE_DIR) + "/scenes/blinds/blinds.json").scene;
    r->tracer = std::make_unique<Tracer>(r->scene);
    r->rays = cameraAndBounceRays(r->scene, *r->tracer, 1 << 19);
    return r;
  }();
  return *rs;
}

template <bool Occlusion>
void BM_Rays(benchmark::State& state) {
  RayScene& rs = blinds();
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(0)));
  uint64_t hits = 0;
  for (auto _ : state) {
    std::atomic<uint64_t> h{0};
    tbb::parallel_for(tbb::blocked_range<size_t>(0, rs.rays.size(), 4096), [&](const tbb::blocked_range<size_t>& r) {
      uint64_t local = 0;
      for (size_t i = r.begin(); i < r.end(); ++i) {
        if constexpr (Occlusion) {
          local += rs.tracer->occluded(rs.rays[i]);
        } else {
          Hit hit;
          local += rs.tracer->intersect(rs.rays[i], hit);
        }
      }
      h += local;
    });
    hits = h;
  }
  benchmark::DoNotOptimize(hits);
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(rs.rays.size()));
  state.counters["hit_fraction"] = double(hits) / double(rs.rays.size());
}

BENCHMARK_TEMPLATE(BM_Rays, false)->Name("BlindsClosestHit")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_TEMPLATE(BM_Rays, true)->Name("BlindsOcclusion")->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace plc
