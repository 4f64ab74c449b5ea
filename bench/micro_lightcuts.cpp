// Light-tree build and cut selection. Targets for the tree at 1M VPLs: build under 0.5 s
// on 2 cores, under 96 bytes per VPL with the tree (reported as counters).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <map>
#include <vector>

#include "accel/tracer.h"
#include "lightcuts/light_tree_builder.h"
#include "lightcuts/lightcut.h"
#include "render/surface.h"
#include "scene/scene_loader.h"
#include "vpl/vpl_generator.h"

namespace plc {
namespace {

struct Fixture {
  Scene scene;
  std::unique_ptr<Tracer> tracer;
  VplSet vpls;
};

Fixture& blindsVpls(size_t count) {
  static std::map<size_t, Fixture*> cache;
  Fixture*& f = cache[count];
  if (!f) {
    f = new Fixture;
    f->scene = loadScene(std::string(PLC_SOURCE_DIR) + "/scenes/blinds/blinds.json").scene;
    f->tracer = std::make_unique<Tracer>(f->scene);
    VplSettings vs;
    vs.count = count;
    f->vpls = generateVpls(f->scene, *f->tracer, vs);
  }
  return *f;
}

void BM_TreeBuild(benchmark::State& state) {
  Fixture& f = blindsVpls(size_t(state.range(0)));
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, size_t(state.range(1)));
  size_t bytes = 0;
  uint64_t seed = 0;
  for (auto _ : state) {
    LightTrees t = buildLightTrees(VplSet(f.vpls), seed);
    bytes = t.bytes();
    benchmark::DoNotOptimize(t.view[0].nodes);
    ++seed;
  }
  state.counters["vpls"] = double(f.vpls.size());
  state.counters["bytes_per_vpl"] = double(bytes) / double(f.vpls.size());
  state.SetItemsProcessed(int64_t(state.iterations()) * int64_t(f.vpls.size()));
}
BENCHMARK(BM_TreeBuild)
    ->Name("TreeBuildBlinds")
    ->Args({100000, 2})
    ->Args({1000000, 1})
    ->Args({1000000, 2})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_CutSelection(benchmark::State& state) {
  Fixture& f = blindsVpls(size_t(state.range(0)));
  LightTrees trees = buildLightTrees(VplSet(f.vpls), 1);
  const LightTreeView* views = trees.view;
  std::vector<ShadingPoint> points;
  Pcg32 rng = makeRng(2, 2);
  const Camera& cam = f.scene.camera;
  while (points.size() < 512) {
    Ray ray{cam.eye, cam.direction(rng.next() * cam.width, rng.next() * cam.height), kInfinity};
    Hit hit;
    if (!f.tracer->intersect(ray, hit)) continue;
    SurfacePoint s = surfacePoint(f.scene, ray, hit);
    points.push_back(shadingPoint(f.scene, s, hit, ray));
  }
  CutSettings cs;
  cs.clamp = 10.f;
  std::vector<CutEntry> heap(size_t(cs.maxCut + 8));
  TracerVisibility visible{*f.tracer};  // as the renderer traces them: in packets
  uint64_t cut = 0, rays = 0, shaded = 0;
  for (auto _ : state) {
    for (const ShadingPoint& sp : points) {
      CutResult r = lightcut(views, kLightKinds, sp, cs, CutWorkspace{heap.data(), int(heap.size())}, visible);
      cut += uint64_t(r.cutSize);
      rays += uint64_t(r.shadowRays);
      ++shaded;
    }
  }
  state.counters["mean_cut"] = double(cut) / double(shaded);
  state.counters["shadow_rays_per_point"] = double(rays) / double(shaded);
  state.SetItemsProcessed(int64_t(shaded));
}
BENCHMARK(BM_CutSelection)->Name("CutSelectionBlinds")->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace plc
