// End-to-end benchmarks; each prints JSON lines.
//   plc_e2e path [scene.json] [passes] [width]
//       path tracer Mrays/s
//   plc_e2e lightcuts [scene.json] [stride] [vpls ...]
//       lightcuts against brute force on the same VPL set at the scene's resolution, on the
//       pixels whose x and y are multiples of stride (brute force over every pixel at 100k
//       VPLs would take most of an hour): time ratio, mean relative error, cut sizes.
//       A tree's representatives serve every pixel, so one tree's mean error over the
//       pixels is one draw of a correlated sum: errors are averaged over 8 independent trees
//       (same VPLs, same camera rays); times and cut sizes are the first tree's (its time
//       the median of 5 runs).
#include <fmt/core.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "accel/tracer.h"
#include "render/film.h"
#include "render/lightcuts_renderer.h"
#include "render/path_renderer.h"
#include "render/progressive.h"
#include "scene/scene_loader.h"

namespace {

using namespace plc;

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int benchPath(const std::string& path, int passes, int width) {
  Scene scene = loadScene(path).scene;
  scene.camera.height = int(double(width) * scene.camera.height / scene.camera.width);
  scene.camera.width = width;
  auto t0 = std::chrono::steady_clock::now();
  Tracer tracer(scene);
  double buildSeconds = seconds(t0);
  PathRenderer renderer(scene, tracer, PathSettings{}, 1, 0);
  Film film(scene.camera.width, scene.camera.height);
  StopCondition stop;
  stop.passes = passes;
  ProgressiveResult r = renderProgressive(renderer, film, stop);
  fmt::print(
      "{{\"bench\": \"path\", \"scene\": \"{}\", \"width\": {}, \"height\": {}, \"spp\": {}, "
      "\"bvh_build_seconds\": {:.4f}, \"render_seconds\": {:.4f}, \"rays\": {}, \"mrays_per_second\": {:.3f}}}\n",
      path, scene.camera.width, scene.camera.height, r.passes, buildSeconds, r.seconds, r.rays,
      double(r.rays) / r.seconds * 1e-6);
  return 0;
}

int benchLightcuts(const std::string& path, int stride, const std::vector<size_t>& counts) {
  Scene scene = loadScene(path).scene;
  Tracer tracer(scene);
  for (size_t n : counts) {
    LightcutsSettings ls;
    ls.vpls = n;
    ls.pixelStride = stride;
    ls.aov = LightcutsSettings::Aov::CutSize;
    LightcutsRenderer lc(scene, tracer, ls);
    ls.bruteForce = true;
    LightcutsRenderer bf(scene, tracer, ls);
    ls.bruteForce = false;
    // Lightcuts takes a tenth of a second here: its time is the median of 5 runs of the
    // same pass (the machines are noisy); brute force runs once.
    PassResult a = lc.renderPass(0);
    IterationStats sa = lc.lastStats();
    std::vector<double> lcSeconds{sa.renderSeconds};
    for (int r = 1; r < 5; ++r) {
      lc.renderPass(0);
      lcSeconds.push_back(lc.lastStats().renderSeconds);
    }
    std::sort(lcSeconds.begin(), lcSeconds.end());
    sa.renderSeconds = lcSeconds[2];
    PassResult b = bf.renderPass(0);
    IterationStats sb = bf.lastStats();
    // Per pixel, |lightcut - brute| / brute over the pixels brute force lights; the first
    // tree's pixels also split by whether their cut reached the maximum.
    const int trees = 8;
    std::vector<double> treeErrors;
    double relMax = 0, relAtMax = 0;
    size_t count = 0, over = 0, atMax = 0;
    for (int t = 0; t < trees; ++t) {
      if (t > 0) {
        ls.treeSalt = uint64_t(t);
        a = LightcutsRenderer(scene, tracer, ls).renderPass(0);
      }
      double relSum = 0;
      count = 0;
      for (size_t i = 0; i < a.image.pixels.size(); ++i) {
        double ref = luminance(b.image.pixels[i]);
        if (ref <= 1e-4) continue;
        double rel = std::fabs(luminance(a.image.pixels[i]) - ref) / ref;
        relSum += rel;
        relMax = std::max(relMax, rel);
        over += rel > ls.errorRatio;
        ++count;
        if (t == 0 && lc.aovImage().pixels[i].r >= float(ls.maxCut)) {
          ++atMax;
          relAtMax += rel;
        }
      }
      treeErrors.push_back(count ? relSum / double(count) : 0.0);
    }
    double relMean = 0, relSpread = 0;
    for (double e : treeErrors) relMean += e / trees;
    for (double e : treeErrors) relSpread += (e - relMean) * (e - relMean) / (trees - 1);
    relSpread = std::sqrt(relSpread);
    size_t vpls = sa.vpls();
    fmt::print(
        "{{\"bench\": \"lightcuts_vs_brute_force\", \"scene\": \"{}\", \"width\": {}, \"height\": {}, "
        "\"pixel_stride\": {}, \"pixels\": {}, \"vpls\": {}, \"error_ratio\": {}, \"mean_cut\": {:.1f}, \"max_cut\": {}, "
        "\"lightcuts_seconds\": {:.4f}, \"brute_force_seconds\": {:.4f}, \"speedup\": {:.1f}, "
        "\"lightcuts_shadow_rays\": {}, \"brute_force_shadow_rays\": {}, \"mean_rel_error\": {:.5f}, "
        "\"mean_rel_error_tree_sd\": {:.5f}, \"trees\": {}, \"pixels_at_max_cut\": {:.4f}, "
        "\"mean_rel_error_at_max_cut\": {:.4f}, \"max_rel_error\": {:.4f}, \"pixels_over_error_ratio\": {:.4f}, \"tree_build_seconds\": {:.4f}, "
        "\"bytes_per_vpl\": {:.1f}}}\n",
        path, scene.camera.width, scene.camera.height, stride, count, vpls, ls.errorRatio, sa.meanCut, sa.maxCut,
        sa.renderSeconds, sb.renderSeconds, sb.renderSeconds / sa.renderSeconds, sa.shadowRays, sb.shadowRays,
        relMean, relSpread, trees, count ? double(atMax) / double(count) : 0.0, atMax ? relAtMax / double(atMax) : 0.0,
        relMax, count ? double(over) / double(count * trees) : 0.0, sa.buildSeconds,
        vpls ? double(sa.treeBytes) / double(vpls) : 0.0);
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  std::string mode = argc > 1 ? argv[1] : "path";
  std::string scene = argc > 2 ? argv[2] : std::string(PLC_SOURCE_DIR) + "/scenes/blinds/blinds.json";
  try {
    if (mode == "path") return benchPath(scene, argc > 3 ? std::stoi(argv[3]) : 8, argc > 4 ? std::stoi(argv[4]) : 256);
    if (mode == "lightcuts") {
      int stride = argc > 3 ? std::stoi(argv[3]) : 16;
      std::vector<size_t> counts;
      for (int i = 4; i < argc; ++i) counts.push_back(size_t(std::stoull(argv[i])));
      if (counts.empty()) counts = {10000, 100000};
      return benchLightcuts(scene, stride, counts);
    }
    fmt::print(stderr, "plc_e2e: unknown mode '{}' (path, lightcuts)\n", mode);
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "plc_e2e: error: {}\n", e.what());
    return 2;
  }
}
