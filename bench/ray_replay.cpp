// How much of a lightcuts iteration's time its rays take: renders one lightcuts iteration of
// a scene (its render block's settings, as `plc render SCENE --integrator lightcuts` would,
// at the given resolution), records every ray it traces, and
// traces them again bare, each thread's rays in its own order, on all cores. Prints JSON:
//   iteration_rays_per_second  rays / render seconds inside the iteration (plc --stats)
//   replay_rays_per_second     the same rays, bare: the rate the iteration could reach at best
//   ray_time_share             the first over the second: the share of the iteration that is rays
//   occlusion_rays_per_second  the micro-benchmark's rays (camera rays and cosine bounces,
//                              occlusion queries: plc_bench BlindsOcclusion on blinds)
//   rate_against_occlusion     iteration rate over that: issue 10's shadow-ray rate
//   ceiling_against_occlusion  replay rate over that: the most the iteration's ray mix allows
//   path_against_occlusion     plc's path tracer on the same scene (a pass of 4 samples per
//                              pixel, rays over its wall time) over the occlusion rate: what
//                              plain path tracing, a vertex's shading per ray pair, reaches
//   path_ceiling_against_occlusion  the path pass's own rays replayed bare, over that rate
//   path_ray_time_share        the first over the second (as ray_time_share)
// Each rate is the median of `reps` interleaved runs (the machines' speed drifts).
//
// Usage: plc_ray_replay SCENE [WIDTH HEIGHT [REPS [CUT_SHARE]]]   (default 256 256 3, the default sharing)
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "accel/ray_recorder.h"
#include "accel/tracer.h"
#include "cli/cli_util.h"
#include "core/error.h"
#include "render/lightcuts_renderer.h"
#include "scene/scene_loader.h"
#include "scene_rays.h"

using namespace plc;

namespace {

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Traces each list's rays in its order, lists split into chunks that threads take in turn.
double trace(const Tracer& tracer, const std::vector<std::vector<RecordedRay>>& lists) {
  constexpr size_t kChunk = 4096;
  struct Chunk {
    const RecordedRay* begin;
    size_t count;
  };
  std::vector<Chunk> chunks;
  for (const auto& l : lists)
    for (size_t i = 0; i < l.size(); i += kChunk) chunks.push_back(Chunk{l.data() + i, std::min(kChunk, l.size() - i)});
  auto t0 = std::chrono::steady_clock::now();
  tbb::parallel_for(size_t(0), chunks.size(), [&](size_t c) {
    uint64_t found = 0;
    for (size_t i = 0; i < chunks[c].count; ++i) {
      const RecordedRay& r = chunks[c].begin[i];
      Hit hit;
      found += r.occlusion ? tracer.occluded(r.ray) : tracer.intersect(r.ray, hit);
    }
    if (found == ~uint64_t(0)) std::abort();  // keeps the work
  });
  return seconds(t0);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: plc_ray_replay SCENE [WIDTH HEIGHT [REPS [CUT_SHARE]]]\n");
    return 2;
  }
  try {
    LoadedScene loaded = loadScene(argv[1]);
    cli::RenderOptions opt;
    cli::setOptions(loaded.renderDefaults, opt);
    opt.width = argc > 3 ? std::atoi(argv[2]) : 256;
    opt.height = argc > 3 ? std::atoi(argv[3]) : 256;
    const int reps = argc > 4 ? std::max(1, std::atoi(argv[4])) : 3;
    if (argc > 5) opt.cutShare = std::max(1, std::atoi(argv[5]));  // else the default (or the render block's)
    opt.integrator = "lightcuts";  // whatever the render block says (the Cornell boxes': path)
    cli::applyResolution(opt, loaded.scene);
    Scene& scene = loaded.scene;
    Tracer tracer(scene);
    cli::RendererSetup setup = cli::makeRenderer(opt, scene, tracer, 0);
    LightcutsRenderer& lc = *setup.lightcuts;

    // With adaptive camera samples (the default), the first pass also sets every pixel's
    // count: render it once so that the recorded and the timed passes use the counts.
    lc.renderPass(0);
    // The iteration's rays: pass 0 once more with the recorder on (the same seed, the same rays).
    RayRecorder recorder;
    tracer.setRecorder(&recorder);
    lc.renderPass(0);
    tracer.setRecorder(nullptr);
    std::vector<std::vector<RecordedRay>> lists = recorder.take();
    uint64_t rays = 0, occlusion = 0;
    for (const auto& l : lists)
      for (const RecordedRay& r : l) {
        ++rays;
        occlusion += r.occlusion;
      }
    std::vector<std::vector<RecordedRay>> bench(1);
    for (const Ray& r : cameraAndBounceRays(scene, tracer, 1 << 19)) bench[0].push_back(RecordedRay{r, true});

    // The path tracer on the same scene and film (its defaults: the render block's settings are
    // the VPL integrators'), 4 samples per pixel a pass.
    cli::RenderOptions pathOpt;
    pathOpt.width = opt.width;
    pathOpt.height = opt.height;
    pathOpt.integrator = "path";
    pathOpt.spp = 4;
    pathOpt.sppGiven = true;
    pathOpt.compensate = false;  // a VPL option
    cli::RendererSetup pathSetup = cli::makeRenderer(pathOpt, scene, tracer, 0);
    RayRecorder pathRecorder;  // its pass 0's rays (and a warm-up)
    tracer.setRecorder(&pathRecorder);
    pathSetup.renderer->renderPass(0);
    tracer.setRecorder(nullptr);
    std::vector<std::vector<RecordedRay>> pathLists = pathRecorder.take();
    uint64_t pathRays = 0;
    for (const auto& l : pathLists) pathRays += l.size();

    std::vector<double> iteration, replay, bare, path, pathReplay;
    uint64_t iterationRays = 0;
    for (int k = 0; k < reps; ++k) {
      PassResult p = lc.renderPass(0);
      iterationRays = p.rays;
      iteration.push_back(double(p.rays) / lc.lastStats().renderSeconds);
      replay.push_back(double(rays) / trace(tracer, lists));
      bare.push_back(double(bench[0].size()) / trace(tracer, bench));
      auto t0 = std::chrono::steady_clock::now();
      PassResult pp = pathSetup.renderer->renderPass(0);
      path.push_back(double(pp.rays) / seconds(t0));
      pathReplay.push_back(double(pathRays) / trace(tracer, pathLists));
    }
    double it = median(iteration), re = median(replay), oc = median(bare), pa = median(path), pr = median(pathReplay);
    std::printf(
        "{\"scene\": \"%s\", \"width\": %d, \"height\": %d, \"rays\": %llu, \"recorded_rays\": %llu, "
        "\"occlusion_fraction\": %.4f, \"iteration_rays_per_second\": %.4g, \"replay_rays_per_second\": %.4g, "
        "\"ray_time_share\": %.3f, \"occlusion_rays_per_second\": %.4g, \"rate_against_occlusion\": %.3f, "
        "\"ceiling_against_occlusion\": %.3f, \"path_rays_per_second\": %.4g, \"path_against_occlusion\": %.3f, "
        "\"path_ceiling_against_occlusion\": %.3f, \"path_ray_time_share\": %.3f}\n",
        argv[1], scene.camera.width, scene.camera.height, (unsigned long long)iterationRays, (unsigned long long)rays,
        double(occlusion) / double(rays), it, re, it / re, oc, it / oc, re / oc, pa, pa / oc, pr / oc, pa / pr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plc_ray_replay: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
