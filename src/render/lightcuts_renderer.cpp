#include "render/lightcuts_renderer.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "core/rng.h"
#include "lightcuts/light_tree_builder.h"
#include "render/parallel.h"
#include "render/surface.h"
#include "vpl/vpl_generator.h"

namespace plc {
namespace {

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

float defaultClamp(const Scene& scene, const Tracer& tracer) {
  // D: the diagonal of the box holding what the camera sees, between the 2nd and 98th
  // percentiles per axis, so that a little far-away geometry seen through a window does
  // not set the scale of a room.
  const Camera& cam = scene.camera;
  std::vector<float> axes[3];
  const int n = 64;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      Ray ray{cam.eye, cam.direction((x + 0.5f) * cam.width / n, (y + 0.5f) * cam.height / n), kInfinity};
      Hit hit;
      if (!tracer.intersect(ray, hit)) continue;
      Vec3f p = ray.o + ray.d * hit.t;
      for (int a = 0; a < 3; ++a) axes[a].push_back(p[a]);
    }
  float d = scene.bounds.diagonal();
  if (axes[0].size() >= 16) {
    Vec3f ext;
    for (int a = 0; a < 3; ++a) {
      std::sort(axes[a].begin(), axes[a].end());
      size_t lo = axes[a].size() * 2 / 100, hi = axes[a].size() * 98 / 100;
      ext[a] = axes[a][hi] - axes[a][lo];
    }
    d = length(ext);
  }
  if (!(d > 0.f)) d = 1.f;
  return 1.f / sqr(0.01f * d);
}

size_t renderBufferBytes(int width, int height, int maxCut, bool cutSizeAov, int threads) {
  size_t pixels = size_t(width) * size_t(height);
  size_t perPixel = 3 * sizeof(double) + 3 * sizeof(float);  // film sum + pass image
  if (cutSizeAov) perPixel *= 2;
  return pixels * perPixel + size_t(threads) * size_t(maxCut + 8) * sizeof(CutEntry);
}

LightcutsRenderer::LightcutsRenderer(const Scene& scene, const Tracer& tracer, LightcutsSettings settings)
    : m_scene(scene), m_tracer(tracer), m_settings(settings) {
  m_schedule.b1 = settings.clamp > 0.f ? settings.clamp : defaultClamp(scene, tracer);
  m_schedule.alpha = settings.alpha;
}

PassResult LightcutsRenderer::renderPass(int index) {
  auto t0 = std::chrono::steady_clock::now();
  IterationStats st;
  const float clamp = m_schedule.bound(index + 1);
  st.clamp = clamp;
  VplSettings vs;
  vs.count = m_settings.vpls;
  vs.seed = m_settings.seed;
  vs.iteration = m_settings.sameVplSet ? 0 : uint64_t(index);
  VplSet set = generateVpls(m_scene, m_tracer, vs);
  st.vplSeconds = since(t0);
  st.indirectVpls = set.indirect;

  auto t1 = std::chrono::steady_clock::now();
  LightTree trees[kLightKinds];
  LightTreeView views[kLightKinds];
  uint64_t treeSeed = hashCombine(hashCombine(m_settings.seed, uint64_t(index)), 0x7472656573ull);
  if (m_settings.treeSalt != 0) treeSeed = hashCombine(treeSeed, m_settings.treeSalt);
  for (int k = 0; k < kLightKinds; ++k) {
    st.vplsByKind[k] = set.lights[k].size();
    trees[k] = LightTree::build(std::move(set.lights[k]), LightKind(k), treeSeed);
    views[k] = trees[k].view();
    st.treeBytes += trees[k].stats().bytes;
  }
  set = VplSet{};
  st.buildSeconds = since(t1);

  auto t2 = std::chrono::steady_clock::now();
  const Camera& cam = m_scene.camera;
  PassResult out;
  out.image = Image(cam.width, cam.height);
  if (m_settings.cutSizeAov) m_cutSize = Image(cam.width, cam.height);
  CutSettings cs;
  cs.errorRatio = m_settings.errorRatio;
  cs.maxCut = m_settings.maxCut;
  cs.clamp = clamp;
  cs.independentShadingReps = m_settings.independentShadingReps;
  int capacity = m_settings.maxCut + kLightKinds + 2;
  tbb::enumerable_thread_specific<std::vector<CutEntry>> heaps([capacity] { return std::vector<CutEntry>(size_t(capacity)); });
  std::atomic<uint64_t> cutSum{0}, shadowRays{0}, shaded{0};
  std::atomic<int> cutMax{0};
  auto visible = [this](const Ray& r) { return !m_tracer.occluded(r); };
  PixelCount count = parallelForPixels(cam.width, cam.height, [&](int x, int y) {
    if (x % m_settings.pixelStride != 0 || y % m_settings.pixelStride != 0) return PixelCount{};
    CutWorkspace ws{heaps.local().data(), capacity};
    uint64_t rays = 0, localCut = 0, localShadow = 0, localShaded = 0, nonFinite = 0;
    int localMax = 0;
    RGB sum{};
    uint64_t pixel = uint64_t(y) * uint64_t(cam.width) + uint64_t(x);
    for (int s = 0; s < m_settings.spp; ++s) {
      Pcg32 rng = makeRng(m_settings.seed, uint64_t(index), pixel, uint64_t(s));
      Ray ray = cam.jitteredRay(x, y, rng);
      Hit hit;
      ++rays;
      if (!m_tracer.intersect(ray, hit)) {
        if (m_scene.hasEnvironment) sum += m_scene.environment.radiance;
        continue;
      }
      SurfacePoint surf = surfacePoint(m_scene, ray, hit);
      if (surf.frontFace) sum += surf.material->ke;
      ShadingPoint sp = shadingPoint(m_scene, surf, hit, ray);
      if (sp.bsdf.isZero()) continue;
      CutResult r = m_settings.bruteForce ? bruteForceVpls(views, kLightKinds, sp, clamp, visible)
                                          : lightcut(views, kLightKinds, sp, cs, ws, visible);
      if (isFinite(r.radiance))
        sum += r.radiance;
      else
        ++nonFinite;  // never enters the film
      localCut += uint64_t(r.cutSize);
      ++localShaded;
      localMax = std::max(localMax, r.cutSize);
      localShadow += uint64_t(r.shadowRays);
    }
    out.image.at(x, y) = sum / float(m_settings.spp);
    if (m_settings.cutSizeAov) m_cutSize.at(x, y) = rgb(float(localCut) / float(m_settings.spp));
    cutSum += localCut;
    shaded += localShaded;
    shadowRays += localShadow;
    int prev = cutMax.load();
    while (localMax > prev && !cutMax.compare_exchange_weak(prev, localMax)) {
    }
    return PixelCount{rays + localShadow, nonFinite};
  });
  out.rays = count.rays;
  out.nonFinite = count.nonFinite;
  st.renderSeconds = since(t2);
  st.shadowRays = shadowRays.load();
  st.maxCut = cutMax.load();
  // Per shading point, as Walter 2005 reports it (sky and emitter hits have no cut).
  st.meanCut = shaded.load() > 0 ? double(cutSum.load()) / double(shaded.load()) : 0.0;
  m_last = st;
  return out;
}

}  // namespace plc
