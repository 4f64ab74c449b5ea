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

// What shading one point needs: the iteration's trees, the cut settings, and the clamp.
struct ShadeContext {
  const Scene& scene;
  const Tracer& tracer;
  const LightTreeView* views;
  CutSettings cut;
  bool bruteForce;
  bool compensate;
  int maxDepth;
};

struct ShadeCounts {
  uint64_t cutSum = 0, shadowRays = 0, shaded = 0, rays = 0, compRays = 0, compHits = 0, compShadowRays = 0;
  int maxCut = 0;
  ShadeCounts& operator+=(const ShadeCounts& o) {
    cutSum += o.cutSum;
    shadowRays += o.shadowRays;
    shaded += o.shaded;
    rays += o.rays;
    compRays += o.compRays;
    compHits += o.compHits;
    compShadowRays += o.compShadowRays;
    maxCut = std::max(maxCut, o.maxCut);
    return *this;
  }
};

RGB shadePoint(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng, int depth,
               ShadeCounts& n);

// Clamping compensation (Kollig & Keller 2004). The clamped VPL estimate at x misses
//   integral over directions of f(wo, wi) cos_x L(y -> x) max(0, 1 - b / G(x, y)) dwi,
// y the surface point seen along wi, G = cos_x cos_y / d^2 with cos_y about y's geometric
// normal (as the VPLs at y have it). One BSDF sample of wi estimates it; G > b needs
// d^2 < cos_x cos_y / b <= cos_x / b, so the ray stops there. L(y -> x) is what the VPLs at y
// stand for: y's emission (area lights' direct VPLs) and its reflected light, the lightcut
// at y with its own compensation. With portals, the sky's direct light is VPLs on the
// portals, so a ray that leaves through a portal sees the sky's radiance there.
RGB compensation(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng, int depth,
                 ShadeCounts& n) {
  float uLobe = rng.next(), u1 = rng.next(), u2 = rng.next(), uRR = rng.next();
  Vec3f wi;
  float pdf;
  const float b = c.cut.clamp;
  if (!(b < kInfinity) || !sp.bsdf.sample(sp.wo, uLobe, u1, u2, wi, pdf) || dot(wi, sp.ng) <= 0.f) return RGB{};
  float cosX = dot(wi, sp.bsdf.frame.n);
  if (!(cosX > 0.f)) return RGB{};
  RGB beta = sp.bsdf.eval(sp.wo, wi) * (cosX / pdf);
  // Russian roulette below the first compensation vertex, on its throughput.
  if (depth > 0) {
    float q = minf(1.f, maxComponent(beta));
    if (!(q > 0.f) || uRR >= q) return RGB{};
    beta = beta / q;
  }
  float reach = sqrtf(cosX / b);
  Ray ray = spawnRay(sp.p, sp.ng, wi);
  // The nearest portal the ray leaves through within reach.
  const Portal* portal = nullptr;
  float tPortal = reach;
  for (const Portal& p : c.scene.portals)
    if (p.exitAt(ray.o, wi, tPortal, tPortal)) portal = &p;
  ray.tmax = tPortal;
  ++n.compRays;
  ++n.rays;
  Hit hit;
  if (!c.tracer.intersect(ray, hit)) {
    if (!portal) return RGB{};
    float g = cosX * -dot(wi, portal->n) / (tPortal * tPortal);
    if (!(g > b)) return RGB{};
    ++n.compHits;
    return beta * c.scene.environment.radiance * (1.f - b / g);
  }
  SurfacePoint y = surfacePoint(c.scene, ray, hit);
  float g = cosX * fabsf(dot(wi, y.ng)) / (hit.t * hit.t);
  if (!(g > b)) return RGB{};
  ++n.compHits;
  RGB L{};
  if (y.frontFace) L += y.material->ke;
  if (depth + 1 < c.maxDepth) {
    ShadingPoint spy = shadingPoint(c.scene, y, hit, ray);
    if (!spy.bsdf.isZero()) L += shadePoint(c, spy, ws, rng, depth + 1, n);
  }
  return beta * L * (1.f - b / g);
}

// Radiance reflected at sp toward sp.wo by the iteration's VPLs: the lightcut (or every
// VPL), plus the compensation of its clamp. depth 0 is the camera's hit.
RGB shadePoint(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng, int depth,
               ShadeCounts& n) {
  auto visible = [&c](const Ray& r) { return !c.tracer.occluded(r); };
  CutResult r = c.bruteForce ? bruteForceVpls(c.views, kLightKinds, sp, c.cut.clamp, visible)
                             : lightcut(c.views, kLightKinds, sp, c.cut, ws, visible);
  n.shadowRays += uint64_t(r.shadowRays);
  n.rays += uint64_t(r.shadowRays);
  if (depth > 0) n.compShadowRays += uint64_t(r.shadowRays);
  if (depth == 0) {
    n.cutSum += uint64_t(r.cutSize);
    ++n.shaded;
    n.maxCut = std::max(n.maxCut, r.cutSize);
  }
  RGB L = r.radiance;
  if (c.compensate) L += compensation(c, sp, ws, rng, depth, n);
  return L;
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
  uint64_t treeSeed = hashCombine(hashCombine(m_settings.seed, uint64_t(index)), 0x7472656573ull);
  if (m_settings.treeSalt != 0) treeSeed = hashCombine(treeSeed, m_settings.treeSalt);
  for (int k = 0; k < kLightKinds; ++k) st.vplsByKind[k] = set.count(LightKind(k));
  LightTrees trees = buildLightTrees(std::move(set), treeSeed);
  st.treeBytes = trees.bytes();
  st.buildSeconds = since(t1);

  auto t2 = std::chrono::steady_clock::now();
  const Camera& cam = m_scene.camera;
  PassResult out;
  out.image = Image(cam.width, cam.height);
  if (m_settings.cutSizeAov) m_cutSize = Image(cam.width, cam.height);
  ShadeContext ctx{m_scene, m_tracer, trees.view, CutSettings{}, m_settings.bruteForce, m_settings.compensate,
                   m_settings.compensationDepth};
  ctx.cut.errorRatio = m_settings.errorRatio;
  ctx.cut.maxCut = m_settings.maxCut;
  ctx.cut.clamp = clamp;
  ctx.cut.independentShadingReps = m_settings.independentShadingReps;
  int capacity = m_settings.maxCut + kLightKinds + 2;
  tbb::enumerable_thread_specific<std::vector<CutEntry>> heaps(
      [capacity] { return std::vector<CutEntry>(size_t(capacity)); });
  tbb::enumerable_thread_specific<ShadeCounts> counts;
  PixelCount count = parallelForPixels(cam.width, cam.height, [&](int x, int y) {
    if (x % m_settings.pixelStride != 0 || y % m_settings.pixelStride != 0) return PixelCount{};
    CutWorkspace ws{heaps.local().data(), capacity};
    ShadeCounts& n = counts.local();
    uint64_t rays0 = n.rays, cut0 = n.cutSum, nonFinite = 0;
    RGB sum{};
    uint64_t pixel = uint64_t(y) * uint64_t(cam.width) + uint64_t(x);
    for (int s = 0; s < m_settings.spp; ++s) {
      Pcg32 rng = makeRng(m_settings.seed, uint64_t(index), pixel, uint64_t(s));
      Ray ray = cam.jitteredRay(x, y, rng);
      Hit hit;
      ++n.rays;
      if (!m_tracer.intersect(ray, hit)) {
        if (m_scene.hasEnvironment) sum += m_scene.environment.radiance;
        continue;
      }
      SurfacePoint surf = surfacePoint(m_scene, ray, hit);
      if (surf.frontFace) sum += surf.material->ke;
      ShadingPoint sp = shadingPoint(m_scene, surf, hit, ray);
      if (sp.bsdf.isZero()) continue;
      RGB L = shadePoint(ctx, sp, ws, rng, 0, n);
      if (isFinite(L))
        sum += L;
      else
        ++nonFinite;  // never enters the film
    }
    out.image.at(x, y) = sum / float(m_settings.spp);
    if (m_settings.cutSizeAov) m_cutSize.at(x, y) = rgb(float(n.cutSum - cut0) / float(m_settings.spp));
    return PixelCount{n.rays - rays0, nonFinite};
  });
  out.rays = count.rays;
  out.nonFinite = count.nonFinite;
  ShadeCounts total;
  for (const ShadeCounts& n : counts) total += n;
  st.renderSeconds = since(t2);
  st.shadowRays = total.shadowRays;
  st.maxCut = total.maxCut;
  st.compensationRays = total.compRays;
  st.compensationHits = total.compHits;
  st.compensationShadowRays = total.compShadowRays;
  // Per shading point, as Walter 2005 reports it (sky and emitter hits have no cut).
  st.meanCut = total.shaded > 0 ? double(total.cutSum) / double(total.shaded) : 0.0;
  m_last = st;
  return out;
}

}  // namespace plc
