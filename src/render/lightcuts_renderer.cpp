#include "render/lightcuts_renderer.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "core/rng.h"
#include "lightcuts/light_tree_builder.h"
#include "render/parallel.h"
#include "render/path_integrator.h"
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
  const DirectLighting* direct;  // null: direct light is VPLs
  int directSamples;
  int nestedMaxCut;  // the largest cut at a compensation vertex; 0: path-traced instead
  bool specular;     // the scene has delta or very glossy lobes: paths follow them
  const DirectLighting* nee;  // direct light at very glossy vertices that paths pass through
  int compensationSamples;    // compensation rays at a camera sample's shading point
};

// The longest run of delta and very glossy bounces a camera or gather path follows.
constexpr int kMaxSpecularChain = 16;

struct ShadeCounts {
  uint64_t cutSum = 0, shadowRays = 0, shaded = 0, rays = 0, compRays = 0, compHits = 0, compShadowRays = 0;
  uint64_t directRays = 0, emissionRays = 0, gatherPathRays = 0;
  int maxCut = 0;
  ShadeCounts& operator+=(const ShadeCounts& o) {
    cutSum += o.cutSum;
    shadowRays += o.shadowRays;
    shaded += o.shaded;
    rays += o.rays;
    compRays += o.compRays;
    compHits += o.compHits;
    compShadowRays += o.compShadowRays;
    directRays += o.directRays;
    emissionRays += o.emissionRays;
    gatherPathRays += o.gatherPathRays;
    maxCut = std::max(maxCut, o.maxCut);
    return *this;
  }
};

RGB shadePoint(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng, int depth,
               ShadeCounts& n);
RGB cutRadiance(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, int depth, ShadeCounts& n,
                float* maxBound = nullptr);
// A camera sample's compensation, for the pilot's choice of compensation rays: its first two
// rays' estimates (each unweighted) and the rays that the rays after the first took.
struct CompSplit {
  RGB first, second;
  uint64_t extraRays = 0;
};
// `base`: sp is a very glossy plastic's base whose sampled direct light was estimated already
// (specularStep), with that estimate's BSDF sample, if it drew one, as the base's own.
// `split`: filled where the compensation runs (depth 0 only).
RGB shadeSample(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng, int depth,
                ShadeCounts& n, const Vec2f* strata, const TracedBsdfSample* base = nullptr, CompSplit* split = nullptr);

constexpr uint64_t kCutPickStream = 0x4375745069636b21ull;  // "CutPick!"
constexpr uint64_t kEmissionStream = 0x456d697373696f6eull;  // "Emission"
constexpr uint64_t kSampledRepStream = 0x53616d7052657073ull;  // "SampReps"

// What a camera ray (or one that left a delta bounce) sees directly: an emitter's front face,
// or where it leaves the scene the sky and the suns' disks.
RGB seenDirectly(const Scene& scene, const Ray& ray, bool found, const Hit& hit) {
  if (!found) return (scene.hasEnvironment ? scene.environment.eval(ray.d) : RGB{}) + scene.sunRadiance(ray.d);
  const Material& m = scene.material(hit.prim);
  if (isBlack(m.ke) || !(dot(ray.d, scene.geometricNormal(hit.prim)) < 0.f)) return RGB{};
  return scene.emission(hit.prim, hit.b1, hit.b2);
}

// The light reflected at the hit of `ray` back along it, path-traced with the renderer's
// sampled direct light at every vertex (every directional light exactly, the sky through the
// portals by solid angle: what the path tracer's one-light-by-power sampling lacks). A
// continuation ray that finds an emitter or the sky adds nothing: estimate() counted it,
// with its own BSDF sample. Not for scenes with point lights (estimate() leaves them out).
// Not inlined, so that profiles (tools/profile_iteration.py) see it as a stage.
// `first`: the surface point of `hit` (the caller has it). Its rays count in n.rays and in
// pathRays.
[[gnu::noinline]] RGB reflectedByPath(const ShadeContext& c, Ray ray, Hit hit, const SurfacePoint& first, Pcg32& rng,
                                      ShadeCounts& n, uint64_t& pathRays) {
  RGB L{}, beta = rgb(1.f);
  for (int depth = 0; depth < 256; ++depth) {
    SurfacePoint y = depth == 0 ? first : surfacePoint(c.scene, ray, hit);
    ShadingPoint sp = shadingPoint(c.scene, y, hit, ray);
    if (sp.bsdf.isZero()) break;
    // The light sample's BSDF direction (estimate()'s, for MIS) is also where the path goes on.
    TracedBsdfSample next;
    // Where the sky, the only light sampled, fills much of the view, BSDF samples alone find
    // it: the continuation counts it on escape, and estimate() gives the directional lights.
    const bool skyByBsdf = c.direct->skyByBsdf(sp.p);
    if (!sp.bsdf.isDelta()) {
      uint64_t rays = 0;
      L += beta * c.direct->estimate(c.tracer, sp, rng, skyByBsdf ? 0 : c.directSamples, rays, nullptr, &next);
      n.rays += rays;
      pathRays += rays;
    }
    float uRR = rng.next();
    if (!next.sampled) {
      float uLobe = rng.next(), u1 = rng.next(), u2 = rng.next();
      BsdfSample bs;
      next.valid = sp.bsdf.sample(sp.wo, uLobe, u1, u2, bs) && sameSide(bs.wi, sp.ng, sp.bsdf.frame.n);
      next.bs = bs;
      if (next.valid && !(depth == 0 && bs.delta) && !isBlack(bs.weight)) {
        next.ray = spawnRay(sp.p, sp.ng, bs.wi);
        ++n.rays;
        ++pathRays;
        next.found = c.tracer.intersect(next.ray, next.hit);
      }
    }
    if (!next.valid) break;
    const BsdfSample& bs = next.bs;
    if (depth == 0 && bs.delta) break;  // the first vertex's delta lobes carry no VPL light: not clamped
    beta *= bs.weight;
    float q = minf(1.f, maxComponent(beta));
    if (!(q > 0.f) || !isFinite(beta) || uRR >= q) break;
    beta = beta / q;
    ray = next.ray;
    hit = next.hit;
    // estimate() leaves delta lobes out: what a delta sample finds counts here, and so does
    // every sample's sky where estimate() left the sky to them.
    if (!next.found) {
      if ((bs.delta || skyByBsdf) && c.scene.hasEnvironment) L += beta * c.scene.environment.eval(ray.d);
      if (bs.delta) L += beta * c.scene.sunRadiance(ray.d);  // estimate() samples the suns exactly
      break;
    }
    if (bs.delta && dot(ray.d, c.scene.geometricNormal(hit.prim)) < 0.f) L += beta * c.scene.emission(hit.prim, hit.b1, hit.b2);
  }
  return L;
}

// The light reflected at y (the hit of `ray`) back along it, direct and indirect, path-traced
// and never clamped: reflectedByPath, or the path tracer where the scene has point lights or
// the VPLs carry the direct light. y's delta lobes are left out; y's emission counts only with
// `emission` (which only the VPLs' direct light asks for). Its rays count in n.rays and in
// pathRays.
RGB reflectedByPathAt(const ShadeContext& c, const Ray& ray, const Hit& hit, const SurfacePoint& y, bool emission,
                      Pcg32& rng, ShadeCounts& n, uint64_t& pathRays) {
  if (c.direct && c.scene.pointLights.empty()) return reflectedByPath(c, ray, hit, y, rng, n, pathRays);
  uint64_t rays = 0;
  PathSettings ps;
  ps.firstNonDelta = true;
  RGB L = pathRadianceAtHit(c.scene, c.tracer, ps, ray, hit, emission, rng, rays);
  n.rays += rays;
  pathRays += rays;
  return L;
}

// The nearest portal that `ray` leaves the interior through before tmax, and where (t).
const Portal* portalLeftThrough(const Scene& scene, const Ray& ray, float tmax, float& t) {
  const Portal* nearest = nullptr;
  t = tmax;
  for (const Portal& p : scene.portals)
    if (p.exitAt(ray.o, ray.d, t, t)) nearest = &p;
  return nearest;
}

// Clamping compensation (Kollig & Keller 2004). The clamped VPL estimate at x misses
//   integral over directions of f(wo, wi) cos_x L(y -> x) max(0, 1 - b / G(x, y)) dwi,
// y the surface point seen along wi, G = cos_x cos_y / d^2 with cos_y about y's geometric
// normal (as the VPLs at y have it). One BSDF sample of wi estimates it; G > b needs
// d^2 < cos_x cos_y / b <= cos_x / b, so the ray stops there. L(y -> x) is what the VPLs at y
// stand for: y's emission (area lights' direct VPLs) and its reflected light, the lightcut
// at y with its own compensation. With portals, the sky's direct light is VPLs on the
// portals, so a ray that leaves through a portal sees the sky's radiance there. With sampled
// direct light, no VPL stands for emission (area lights or the sky): only the light
// reflected at y, its sampled direct light included.
//
// `traced`: the BSDF direction that the sampled direct light drew at sp and traced (its
// closest hit, unbounded), used here instead of a new one: the same distribution, one ray less.
[[gnu::noinline]] RGB compensation(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng,
                                   int depth, ShadeCounts& n, const Vec2f* strata = nullptr,
                                   const TracedBsdfSample* traced = nullptr) {
  const float b = c.cut.clamp;
  if (!(b < kInfinity)) return RGB{};
  float uRR = rng.next();
  // Delta lobes are the camera path's to follow: the clamp concerns the VPLs' lobes only.
  BsdfSample bs;
  if (traced) {
    if (!traced->valid) return RGB{};
    bs = traced->bs;
  } else {
    float uLobe = rng.next(), u1 = rng.next(), u2 = rng.next();
    if (strata) {
      u1 = strata->x;
      u2 = strata->y;
    }
    if (!sp.bsdf.sample(sp.wo, uLobe, u1, u2, bs)) return RGB{};
  }
  if (bs.delta || dot(bs.wi, sp.ng) <= 0.f) return RGB{};
  Vec3f wi = bs.wi;
  float cosX = dot(wi, sp.bsdf.frame.n);
  if (!(cosX > 0.f)) return RGB{};
  RGB beta = bs.weight;
  // Russian roulette below the first compensation vertex, on its throughput.
  if (depth > 0) {
    float q = minf(1.f, maxComponent(beta));
    if (!(q > 0.f) || uRR >= q) return RGB{};
    beta = beta / q;
  }
  float reach = sqrtf(cosX / b);
  Ray ray = spawnRay(sp.p, sp.ng, wi);
  // The nearest portal the ray leaves through within reach.
  float tPortal;
  const Portal* portal = portalLeftThrough(c.scene, ray, reach, tPortal);
  ray.tmax = tPortal;
  ++n.compRays;
  Hit hit;
  bool found;
  if (traced) {
    found = traced->found && traced->hit.t < tPortal;
    hit = traced->hit;
  } else {
    ++n.rays;
    found = c.tracer.intersect(ray, hit);
  }
  if (!found) {
    if (!portal || c.direct || !c.scene.skyOnPortals()) return RGB{};
    float g = cosX * -dot(wi, portal->n) / (tPortal * tPortal);
    if (!(g > b)) return RGB{};
    ++n.compHits;
    return beta * c.scene.environment.eval(wi) * (1.f - b / g);
  }
  // The clamp's test needs only the triangle's normal: the rest of y only where it passes.
  float g = cosX * fabsf(dot(wi, c.scene.geometricNormal(hit.prim))) / (hit.t * hit.t);
  if (!(g > b)) return RGB{};
  SurfacePoint y = surfacePoint(c.scene, ray, hit);
  // No VPL is left on a pass-through surface, so none there was clamped.
  if (c.specular && surfaceBsdf(c.scene, y, hit, -wi).passThrough()) return RGB{};
  ++n.compHits;
  RGB L{};
  if (c.nestedMaxCut == 0) {
    // Path-traced: the light leaving y, never clamped (its emission too when the VPLs carry
    // the direct light).
    L = reflectedByPathAt(c, ray, hit, y, !c.direct, rng, n, n.compShadowRays);
    return beta * L * (1.f - b / g);
  }
  if (!c.direct) L += y.emitted(c.scene);
  if (depth + 1 < c.maxDepth) {
    ShadingPoint spy = shadingPoint(c.scene, y, hit, ray);
    if (!spy.bsdf.isZero()) L += shadePoint(c, spy, ws, rng, depth + 1, n);
  }
  return beta * L * (1.f - b / g);
}

RGB specularGather(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng, int depth,
                   ShadeCounts& n, const TracedBsdfSample* known = nullptr);

// The point lights' direct light at sp, exactly, by their own tree's cut (no VPL, no clamp).
// Where the BSDF transmits (rough glass), light from behind the surface counts too, which the
// cut's bounds (for the hemisphere above) leave out: there every point light, one by one.
RGB pointLightsDirect(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, ShadeCounts& n) {
  const LightTreeView& omni = c.views[int(LightKind::Omni)];
  if (omni.lightCount == 0) return RGB{};
  if (sp.bsdf.transmits()) {
    RGB L{};
    for (int32_t j = 0; j < omni.lightCount; ++j) {
      const Vpl& v = omni.lights[j];
      Vec3f d = v.p - sp.p;
      float d2 = lengthSquared(d);
      if (!(d2 > 0.f)) continue;
      Vec3f wi = d * (1.f / sqrtf(d2));
      if (!sp.bsdf.accepts(wi, sp.ng)) continue;
      RGB f = sp.bsdf.eval(sp.wo, wi) * v.power * (fabsf(dot(wi, sp.bsdf.frame.n)) * omniFalloff(v, -wi) / d2);
      if (isBlack(f)) continue;
      ++n.shadowRays;
      ++n.rays;
      if (!c.tracer.occluded(vplShadowRay(sp, v, LightKind::Omni))) L += f;
    }
    return L;
  }
  TracerVisibility visible{c.tracer};
  CutResult r = c.bruteForce ? bruteForceVpls(&omni, 1, sp, c.cut.clamp, visible) : lightcut(&omni, 1, sp, c.cut, ws, visible);
  n.shadowRays += uint64_t(r.shadowRays);
  n.rays += uint64_t(r.shadowRays);
  return r.radiance;
}

// The other lights' direct light at sp by next-event estimation with MIS (DirectLighting),
// `samples` light and BSDF samples, the first with the stratified numbers `strata` if given.
RGB sampledDirect(const ShadeContext& c, const ShadingPoint& sp, Pcg32& rng, ShadeCounts& n, TracedBsdfSample* traced,
                  const Vec2f* strata, int samples) {
  if (c.nee->empty()) return RGB{};
  uint64_t rays = 0;
  RGB L = c.nee->estimate(c.tracer, sp, rng, samples, rays, strata, traced);
  n.rays += rays;
  n.directRays += rays;
  return L;
}

// The direct light a very glossy (non-delta) vertex reflects, where paths pass through it:
// point lights exactly by their own tree's cut (no VPL, no clamp), the others by next-event
// estimation with MIS (DirectLighting), whose own BSDF sample finds emitters and the sky, so
// that the path continuing from here adds no emission. No VPL lights such a vertex.
// `traced`, if given, receives the light sample's BSDF direction and hit (where it is taken).
RGB passThroughDirect(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng,
                      ShadeCounts& n, TracedBsdfSample* traced) {
  return sampledDirect(c, sp, rng, n, traced, nullptr, 1) + pointLightsDirect(c, sp, ws, n);
}

// The closest hit of `ray`: `known`'s if the ray was traced already (its ray counted where
// it was traced; `known` is then used up), else traced here.
bool closestHit(const Tracer& tracer, const Ray& ray, const TracedBsdfSample*& known, Hit& hit, ShadeCounts& n) {
  if (known) {
    hit = known->hit;
    bool found = known->found;
    known = nullptr;
    return found;
  }
  ++n.rays;
  return tracer.intersect(ray, hit);
}

// One vertex of a path that follows delta lobes and pass-through surfaces (the camera's and
// followSpecular's), with the BSDF sample's numbers given. Follow: beta, ray and `emission`
// (the next hit's emission and the sky count, since a delta was followed) are updated; where
// the direct light's BSDF sample at a very glossy vertex is where the path goes on, `next`
// holds its ray's hit (next->sampled), which the caller uses instead of tracing. Shade:
// sp is where a cut shades, its non-delta part chosen with probability 1 - deltaProb. End: the
// sample left nothing to follow. At a very glossy vertex, `direct` receives its direct light
// (times beta), Follow or End.
//
// `splitCoat` (the camera's path, whose shading points the pixel's cut shades), with sampled
// direct light: at a very glossy rough plastic, the sampled direct light of both lobes is
// estimated as at any very glossy vertex; then the coat is followed with probability
// coatProb, or else its base is shaded, less its direct light (ShadeBase: sp then holds the
// base alone, `next` the base's traced sample), as a smooth plastic's delta coat and base are.
// Elsewhere the whole BSDF is passed through: a gather path's first hit must not be shaded (no
// VPL is left on a very glossy surface to stand for the light it reflects).
enum class SpecularStep { Follow, Shade, ShadeBase, End };
SpecularStep specularStep(const ShadeContext& c, ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng,
                          ShadeCounts& n, float uLobe, float u1, float u2, RGB& beta, Ray& ray, bool& emission,
                          RGB& direct, TracedBsdfSample& next, bool splitCoat = false,
                          const Vec2f** strata = nullptr) {
  next.reset();
  if (splitCoat && c.direct && sp.bsdf.splitsCoat() && dot(sp.wo, sp.bsdf.frame.n) > 0.f) {
    // The sampled lights for both lobes, as at a shaded point (--direct-samples, the pixel's
    // strata, which the coat's branch then uses up); the point lights per lobe (the base's in
    // its cut). The light sample's BSDF sample chooses the lobe (with probability coatProb, as
    // uLobe would) and is the lobe's own sample: the coat's continuation, or the base's first
    // compensation and gather ray (`next`, its weight and pdf the lobe's alone).
    direct = beta * sampledDirect(c, sp, rng, n, &next, strata ? *strata : nullptr, c.directSamples);
    const Bsdf full = sp.bsdf;
    float pc = full.coatProb(sp.wo);
    bool coat = next.sampled ? next.coat : uLobe < pc;
    sp.bsdf = coat ? full.coatOnly() : full.baseOnly();
    beta = beta / (coat ? pc : 1.f - pc);
    if (next.sampled && next.valid) {
      float cosI = dot(next.bs.wi, sp.bsdf.frame.n);
      next.bs.pdf = sp.bsdf.pdf(sp.wo, next.bs.wi);
      next.valid = next.bs.pdf > 0.f && cosI > 0.f;
      if (next.valid) next.bs.weight = sp.bsdf.eval(sp.wo, next.bs.wi) * (cosI / next.bs.pdf);
    }
    if (!coat) return SpecularStep::ShadeBase;
    if (strata) *strata = nullptr;
    direct += beta * pointLightsDirect(c, sp, ws, n);  // the coat goes on below, as any very glossy vertex
  } else if (sp.bsdf.passThrough() && !sp.bsdf.isDelta()) {
    direct = beta * passThroughDirect(c, sp, ws, rng, n, &next);
  }
  if (next.sampled) {
    // The light sample's BSDF direction (a sample of sp's BSDF, as the one below) is where
    // the path goes on, as in a path tracer: its ray is traced already.
    if (!next.valid) return SpecularStep::End;
    emission = next.bs.delta;
    beta *= next.bs.weight;
    ray = next.ray;
    return SpecularStep::Follow;
  }
  BsdfSample bs;
  bool ok = sp.bsdf.sample(sp.wo, uLobe, u1, u2, bs);
  if (!sp.bsdf.passThrough() && !(ok && bs.delta)) return SpecularStep::Shade;
  if (!ok || !sameSide(bs.wi, sp.ng, sp.bsdf.frame.n)) return SpecularStep::End;
  emission = bs.delta;
  beta *= bs.weight;
  ray = spawnRay(sp.p, sp.ng, bs.wi);
  return SpecularStep::Follow;
}

// Follows `ray` through delta lobes and pass-through surfaces (Bsdf::passThrough) and returns
// the light that comes back along it through at least one such bounce: what a light or
// emitter seen through them sends, and at the first shadeable vertex after them all the
// light reflected there (from a camera sample's shading point path-traced, deeper its cut,
// sampled direct light, compensation and own gather). A first hit that is shadeable ends the
// path with nothing: the VPLs and the direct light stand for the light it reflects. `first`
// false: the ray itself left a delta bounce. `known`: the ray's closest hit, already traced.
// `cosFrom`: with `first`, the ray's cosine to the shading normal where it starts.
RGB followSpecular(const ShadeContext& c, Ray ray, const CutWorkspace& ws, Pcg32& rng, int depth, ShadeCounts& n,
                   bool first, const TracedBsdfSample* known = nullptr, float cosFrom = 0.f) {
  RGB L{}, beta = rgb(1.f);
  bool emission = !first;  // the ray left a delta lobe: what it finds, no light sample found
  // With the sky's direct light as VPLs on the portals (VPL direct light), those VPLs stand for
  // the sky's radiance along every direction from a shading point that leaves through a portal,
  // as if nothing stood outside: L min(1, b / G), G = cos_x cos_portal / t^2 the clamped
  // geometry term, or L where compensation restores the rest. Where such a first ray meets
  // glass beyond the portal (a window pane), or in its plane (within the shadow rays' offset,
  // which the VPLs' shadow rays stop short of), the path followed here estimates what really
  // arrives along it; it counts that less what the VPLs gave (a control variate: the sum is
  // unbiased, not the sky twice).
  const bool portalSkyVpls = first && !c.direct && c.scene.skyOnPortals() && cosFrom > 0.f;
  TracedBsdfSample next;
  for (int k = 0; k < kMaxSpecularChain; ++k) {
    Hit hit;
    if (!closestHit(c.tracer, ray, known, hit, n)) {
      if (emission) L += beta * seenDirectly(c.scene, ray, false, hit);
      break;
    }
    SurfacePoint y = surfacePoint(c.scene, ray, hit);
    if (emission) L += beta * y.emitted(c.scene);
    ShadingPoint sp = shadingPoint(c.scene, y, hit, ray);
    if (sp.bsdf.isZero()) break;
    float tPortal = 0.f;
    const Portal* pastPortal =
        k == 0 && portalSkyVpls
            ? portalLeftThrough(c.scene, ray, hit.t + 2.f * rayOffsetScale(ray.o + ray.d * hit.t), tPortal)
            : nullptr;
    const Vec3f firstDir = ray.d;
    float uLobe = rng.next(), u1 = rng.next(), u2 = rng.next(), uRR = rng.next();
    RGB direct{};
    SpecularStep step = specularStep(c, sp, ws, rng, n, uLobe, u1, u2, beta, ray, emission, direct, next);
    L += direct;
    // Followed (not shaded): this path stands for the light along firstDir, not the VPLs.
    if (pastPortal && (step == SpecularStep::Follow || step == SpecularStep::End)) {
      float g = cosFrom * -dot(firstDir, pastPortal->n) / (tPortal * tPortal);
      float vplShare = c.compensate || !(g > c.cut.clamp) ? 1.f : c.cut.clamp / g;
      L = L - c.scene.environment.eval(firstDir) * vplShare;
    }
    if (step == SpecularStep::End) break;
    if (step == SpecularStep::Follow) {
      if (k > 0 || depth > 0) {
        float q = minf(1.f, maxComponent(beta));
        if (!(q > 0.f) || !isFinite(beta) || uRR >= q) break;
        beta = beta / q;
      }
      first = false;
      if (next.sampled) known = &next;
      continue;
    }
    if (!first && depth + 1 < c.maxDepth) {
      // The shadeable part of this vertex, chosen with probability 1 - deltaProb.
      RGB w = beta / (1.f - sp.bsdf.deltaProb(sp.wo));
      if (depth == 0) {
        // From a camera sample's shading point, the light reflected here is path-traced:
        // cheaper than a cut, and as good where the gather scatters (docs/lightcuts.md,
        // "Several camera samples, one cut").
        L += w * reflectedByPathAt(c, ray, hit, y, false, rng, n, n.gatherPathRays);
      } else {
        L += w * (cutRadiance(c, sp, ws, c.nestedMaxCut > 0 ? depth + 1 : 0, n) +
                  shadeSample(c, sp, ws, rng, depth + 1, n, nullptr));
      }
    }
    break;
  }
  return L;
}

// What reaches sp through delta and very glossy surfaces (a mirror, glass, plastic's smooth
// coat): no VPL stands for it, because VPLs are left only where a cut can shade and shine
// along straight shadow rays. One sample of sp's non-delta lobes, followed by followSpecular.
RGB specularGather(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng, int depth,
                   ShadeCounts& n, const TracedBsdfSample* known) {
  if (!c.specular) return RGB{};
  if (known) {
    // The direct light's BSDF sample, already traced: drawn as one of its own would be.
    if (!known->valid || known->bs.delta) return RGB{};
    return known->bs.weight *
           followSpecular(c, known->ray, ws, rng, depth, n, true, known, dot(known->bs.wi, sp.bsdf.frame.n));
  }
  float uLobe = rng.next(), u1 = rng.next(), u2 = rng.next();
  BsdfSample bs;
  if (!sp.bsdf.sample(sp.wo, uLobe, u1, u2, bs) || bs.delta || !sameSide(bs.wi, sp.ng, sp.bsdf.frame.n)) return RGB{};
  return bs.weight *
         followSpecular(c, spawnRay(sp.p, sp.ng, bs.wi), ws, rng, depth, n, true, nullptr, dot(bs.wi, sp.bsdf.frame.n));
}

// A cut's shadow rays, and at the camera's shading point (depth 0) its size, in the counts.
void countCut(const CutResult& r, int depth, ShadeCounts& n) {
  n.shadowRays += uint64_t(r.shadowRays);
  n.rays += uint64_t(r.shadowRays);
  if (depth > 0) n.compShadowRays += uint64_t(r.shadowRays);
  if (depth == 0) {
    n.cutSum += uint64_t(r.cutSize);
    ++n.shaded;
    n.maxCut = std::max(n.maxCut, r.cutSize);
  }
}

// Radiance reflected at sp toward sp.wo by the iteration's VPLs as its lightcut (or every
// VPL) estimates it, clamped. depth 0 is the camera's hit; deeper cuts (at compensation
// vertices) stop at c.nestedMaxCut clusters.
RGB cutRadiance(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, int depth, ShadeCounts& n,
                float* maxBound) {
  TracerVisibility visible{c.tracer};
  CutSettings cs = c.cut;
  if (depth > 0) cs.maxCut = std::min(cs.maxCut, c.nestedMaxCut);
  CutResult r = c.bruteForce ? bruteForceVpls(c.views, kLightKinds, sp, cs.clamp, visible)
                             : lightcut(c.views, kLightKinds, sp, cs, ws, visible);
  countCut(r, depth, n);
  if (maxBound) *maxBound = r.maxBound;
  return r.radiance;
}

// The first lightcut chosen in a block of pixels (LightcutsSettings::cutShare), for the
// block's other camera cuts to shade.
struct SharedCut {
  std::vector<int32_t> trees;
  std::vector<NodeRef> refs;
  int count = 0;
  bool valid = false;
  Vec3f p, n;
  float reach2 = 0.f;  // squared distance within which another point may use it
  float maxBound = 0.f;
  BsdfType type = BsdfType::Phong;
  bool glossy = false;
  bool accepts(const ShadingPoint& sp) const {
    return valid && sp.bsdf.type == type && sp.bsdf.hasGlossy() == glossy && dot(sp.bsdf.frame.n, n) >= 0.9f &&
           lengthSquared(sp.p - p) <= reach2;
  }
};

// A camera sample's lightcut, or with cut sharing the block's shared cut shaded at sp: the
// first cut chosen in the block is recorded for the others.
RGB cameraCut(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, SharedCut* shared, Vec3f eye,
              ShadeCounts& n) {
  if (!shared) return cutRadiance(c, sp, ws, 0, n);
  // Glossy VPLs' lobes change fast with the receiver's position: a cluster of them that the
  // cut left whole where it was chosen may light sp through their lobes. Where one's bound at
  // sp exceeds twice the largest bound the cut left unrefined, sp chooses its own cut: that
  // removes most of the variance that sharing added on cornell-glossy (docs/lightcuts.md).
  if (shared->accepts(sp) && cutFits(c.views, shared->trees.data(), shared->refs.data(), shared->count, sp,
                                     c.cut.clamp, 2.f * shared->maxBound, int(LightKind::Glossy))) {
    TracerVisibility visible{c.tracer};
    CutResult r =
        shadeCut(c.views, shared->trees.data(), shared->refs.data(), shared->count, sp, c.cut.clamp, visible, ws.repRng);
    countCut(r, 0, n);
    return r.radiance;
  }
  if (shared->valid) return cutRadiance(c, sp, ws, 0, n);
  CutWorkspace rec = ws;
  rec.cutTrees = shared->trees.data();
  rec.cutRefs = shared->refs.data();
  rec.cutCount = &shared->count;
  RGB L = cutRadiance(c, sp, rec, 0, n, &shared->maxBound);
  shared->valid = true;
  shared->p = sp.p;
  shared->n = sp.bsdf.frame.n;
  shared->reach2 = sqr(0.05f) * lengthSquared(sp.p - eye);
  shared->type = sp.bsdf.type;
  shared->glossy = sp.bsdf.hasGlossy();
  return L;
}

// What every camera sample gets besides its emission and (at some samples) its lightcut:
// the sampled direct light, the compensation of the clamp, and what comes through delta and
// very glossy bounces (specularGather). `strata`: three 2D numbers
// stratified over the pixel's camera samples (light point, BSDF direction, gather direction).
RGB shadeSample(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng, int depth,
                ShadeCounts& n, const Vec2f* strata, const TracedBsdfSample* base, CompSplit* split) {
  RGB L{};
  // The direct light's BSDF ray doubles as the first compensation ray and as the gather's.
  TracedBsdfSample traced;
  if (base) {
    traced = *base;
  } else if (c.direct) {
    uint64_t rays = 0;
    L += c.direct->estimate(c.tracer, sp, rng, c.directSamples, rays, strata,
                            c.compensate || c.specular ? &traced : nullptr);
    n.directRays += rays;
    n.rays += rays;
  }
  if (c.compensate) {
    const int k = depth == 0 ? c.compensationSamples : 1;
    RGB sum{};
    for (int i = 0; i < k; ++i) {
      const bool shared = i == 0 && traced.sampled;
      // The pixel's stratified gather direction goes to the first ray of its own.
      const Vec2f* st = strata && i == (traced.sampled ? 1 : 0) ? strata + 2 : nullptr;
      const uint64_t rays0 = n.rays;
      const RGB ci = compensation(c, sp, ws, rng, depth, n, st, shared ? &traced : nullptr);
      sum += ci;
      if (split && depth == 0) {
        if (i == 0) split->first = ci;
        if (i == 1) split->second = ci;
        if (i > 0) split->extraRays += n.rays - rays0;
      }
    }
    L += sum / float(k);
  }
  return L + specularGather(c, sp, ws, rng, depth, n, traced.sampled ? &traced : nullptr);
}

// Stratified 2D numbers for a pixel's K camera samples: a gx x gy grid of strata (gx the
// largest divisor of K up to sqrt(K)), one jittered point per stratum, each dimension pair
// with its own random order of strata so that pairs do not correlate (pbrt's stratified
// sampler with padding).
constexpr float kBelowOne = 0x1.fffffep-1f;  // the largest float below 1

struct PixelStrata {
  static constexpr int kPairs = 4;  // camera, light point, BSDF direction, gather direction
  int gx = 1, gy = 1;
  void setup(int k) {
    gx = 1;
    for (int d = 1; d * d <= k; ++d)
      if (k % d == 0) gx = d;
    gy = k / gx;
  }
  // The point (jx, jy) in [0, 1)^2 of stratum `cell`.
  Vec2f point(int cell, float jx, float jy) const {
    return Vec2f{minf((float(cell % gx) + jx) / float(gx), kBelowOne), minf((float(cell / gx) + jy) / float(gy), kBelowOne)};
  }
  // values[s * kPairs + pair] for s < K.
  void fill(Pcg32& rng, int k, Vec2f* values, int* order) const {
    for (int pair = 0; pair < kPairs; ++pair) {
      for (int s = 0; s < k; ++s) order[s] = s;
      if (pair > 0)
        for (int s = k - 1; s > 0; --s) std::swap(order[s], order[int(rng.next() * float(s + 1)) % (s + 1)]);
      for (int s = 0; s < k; ++s) {
        float jx = rng.next(), jy = rng.next();
        values[s * kPairs + pair] = point(order[s], jx, jy);
      }
    }
  }
};

// All the light reflected at sp: its lightcut, sampled direct light, compensation and what
// comes through delta lobes.
RGB shadePoint(const ShadeContext& c, const ShadingPoint& sp, const CutWorkspace& ws, Pcg32& rng, int depth,
               ShadeCounts& n) {
  return cutRadiance(c, sp, ws, depth, n) + shadeSample(c, sp, ws, rng, depth, n, nullptr);
}

// Whether some point of material i has a delta or very glossy lobe. glTF's metallic-roughness
// textures set the roughness per point (metallicRoughnessAt), down to the factor times the
// texture's smallest green texel (bilinear lookups stay within the texels' range).
bool mayHaveSpecularLobe(const Scene& scene, size_t i) {
  const Material& m = scene.materials[i];
  if (!m.metallicRoughness) return hasSpecularLobe(scene.bsdfParams[i]);
  float rough = m.roughness;
  if (m.roughnessTexture >= 0) {
    float g = 1.f;
    for (const RGB& t : scene.textures[size_t(m.roughnessTexture)].texels) g = std::min(g, t.g);
    rough *= std::max(g, 0.f);
  }
  // A point is a metal with probability metallic (times the texture's blue), else the
  // material's own type (glTF's plastic or Lambertian Phong; a Mitsuba BSDF of textured alpha)
  // at that roughness.
  BsdfParams p = scene.bsdfParams[i];
  p.alpha = alphaFromRoughness(rough);
  p.alphaV = 0.f;
  if (hasSpecularLobe(p)) return true;
  if (!(p.alpha < kVeryGlossyAlpha)) return false;
  float metallic = m.metallic;
  if (m.metallicTexture >= 0) {
    float b = 0.f;
    for (const RGB& t : scene.textures[size_t(m.metallicTexture)].texels) b = std::max(b, t.b);
    metallic *= b;
  }
  return metallic > 0.f;
}

}  // namespace

double peakBytesPerVpl(const Scene& scene) {
  bool perPoint = std::any_of(scene.materials.begin(), scene.materials.end(),
                              [](const Material& m) { return m.metallicRoughness; });
  return kPeakBytesPerVpl + (perPoint ? 2.2 * double(sizeof(BsdfParams)) : 0.0);
}

float defaultClamp(const Scene& scene, const Tracer& tracer, float distance) {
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
  return 1.f / sqr(distance * d);
}

size_t renderBufferBytes(int width, int height, int maxCut, bool aov, int threads, bool autoSpp, bool autoComp) {
  size_t pixels = size_t(width) * size_t(height);
  size_t perPixel = 3 * sizeof(double) + 3 * sizeof(float);  // film sum + pass image
  if (aov) perPixel *= 2;
  // The emission samples' mask, one byte per pixel (the corner rays' luminance before it, 4
  // bytes per corner, is freed before the first iteration's VPLs exist).
  perPixel += sizeof(uint8_t);
  // Adaptive camera samples: the counts, and during the first iteration its measurements.
  perPixel += sizeof(uint16_t) + sizeof(PilotPixel);
  if (autoSpp) perPixel += 2 * sizeof(CutPilot);
  if (autoSpp && autoComp) perPixel += sizeof(CompPilot);
  return pixels * perPixel + size_t(threads) * size_t(maxCut + 8) * sizeof(CutEntry);
}

LightcutsRenderer::LightcutsRenderer(const Scene& scene, const Tracer& tracer, LightcutsSettings settings)
    : m_scene(scene), m_tracer(tracer), m_settings(settings), m_direct(scene) {
  const bool pathCompensated = settings.compensate && settings.nestedMaxCut == 0;
  m_schedule.b1 = settings.clamp > 0.f ? settings.clamp
                                       : defaultClamp(scene, tracer, pathCompensated ? kPathCompensatedClampDistance : kClampDistance);
  m_schedule.alpha = settings.alpha;
  for (size_t i = 0; i < scene.materials.size(); ++i) m_specular |= mayHaveSpecularLobe(scene, i);
  if (settings.emissionSamples != 0) findEmissionPixels();
}

// One ray through every pixel corner; a pixel whose corners see different light directly (an
// emitter or the sky; by more than kEmissionContrast of the brightest) is marked, with its
// eight neighbours (an emitter's tip or sliver that enters a pixel between its corners crosses
// a neighbour's). The inside of a uniform emitter or of a smooth sky has nothing to resolve and
// is left out. Emitters thinner than a pixel between corners can be missed: their pixels keep
// their spp samples, unbiased as before.
void LightcutsRenderer::findEmissionPixels() {
  constexpr float kEmissionContrast = 0.1f;
  const Camera& cam = m_scene.camera;
  const int w = cam.width, h = cam.height;
  const size_t cw = size_t(w) + 1;
  std::vector<float> corner(cw * (size_t(h) + 1), 0.f);  // luminance seen directly
  tbb::parallel_for(0, h + 1, [&](int j) {
    for (int i = 0; i <= w; ++i) {
      Ray ray{cam.eye, cam.direction(float(i), float(j)), kInfinity};
      Hit hit;
      bool found = m_tracer.intersect(ray, hit);
      RGB L = seenDirectly(m_scene, ray, found, hit);
      corner[size_t(j) * cw + size_t(i)] = luminance(L);
    }
  });
  m_seesEmission.assign(size_t(w) * size_t(h), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      size_t c = size_t(y) * cw + size_t(x);
      float lo = std::min(std::min(corner[c], corner[c + 1]), std::min(corner[c + cw], corner[c + cw + 1]));
      float hi = std::max(std::max(corner[c], corner[c + 1]), std::max(corner[c + cw], corner[c + cw + 1]));
      if (!(hi > 0.f) || hi - lo <= kEmissionContrast * hi) continue;
      for (int yy = std::max(0, y - 1); yy <= std::min(h - 1, y + 1); ++yy)
        for (int xx = std::max(0, x - 1); xx <= std::min(w - 1, x + 1); ++xx) m_seesEmission[size_t(yy) * size_t(w) + size_t(xx)] = 1;
    }
  m_emissionPixels = 0;
  for (uint8_t v : m_seesEmission) m_emissionPixels += v;
  const uint64_t samples = uint64_t(w) * uint64_t(h) * uint64_t(std::max(1, m_settings.spp));
  m_emissionSamples = m_emissionPixels == 0 ? 0
                      : m_settings.emissionSamples > 0
                          ? m_settings.emissionSamples
                          : int(std::min<uint64_t>(LightcutsSettings::kAutoEmissionSamples, samples / m_emissionPixels));
  if (m_emissionSamples == 0) {
    m_seesEmission.clear();
    m_emissionPixels = 0;
  }
}

// With adaptive, the first iteration is also the pilot: what it measures sets the counts of
// the iterations after it; with autoSpp, iteration 1 (at those counts) gives the cuts once
// more, and the mean count of every later iteration is chosen from both. A renderer whose
// first pass is a later one (a resumed render, an MPI rank's) renders iterations 0 (and 1)
// first for the same counts.
// Where every sample of the first two iterations gets a cut (--cut-samples 0 or at least
// spp), the cuts are the samples' own light: nothing to choose between.
bool LightcutsRenderer::choosesSpp() const {
  return m_settings.autoSpp && !m_settings.bruteForce &&
         sppCanBeChosen(m_settings.adaptive, m_settings.spp, m_settings.cutSamples);
}

bool LightcutsRenderer::choosesCompensation() const {
  return choosesSpp() && m_settings.autoCompensationSamples && m_settings.compensate;
}

int LightcutsRenderer::compensationSamplesAt(int index) const {
  if (!choosesCompensation()) return std::max(1, m_settings.compensationSamples);
  return index < 2 || m_sppChoice.compensationSamples < 1 ? LightcutsSettings::kAutoCompensationPilot
                                                          : m_sppChoice.compensationSamples;
}

PassResult LightcutsRenderer::renderPass(int index) {
  // At spp 1 no pixel can take fewer samples, so none can take more: nothing to allocate.
  if (!m_settings.adaptive || m_settings.spp < 2) return iterate(index, nullptr);
  const bool autoSpp = choosesSpp();
  const bool chosen = !autoSpp || m_sppChoice.spp > 0;
  if (!m_pixelSpp.empty() && chosen) return iterate(index, nullptr);
  auto t = std::chrono::steady_clock::now();
  const Camera& cam = m_scene.camera;
  const size_t pixels = size_t(cam.width) * size_t(cam.height);
  SampleAllocation a;
  a.spp = m_settings.spp;
  a.minSpp = std::max(1, m_settings.spp / 2);
  a.maxSpp = 8 * m_settings.spp;
  if (m_pixelSpp.empty()) {
    m_pilot.assign(pixels, PilotPixel{});
    if (autoSpp) m_firstCuts.assign(pixels, CutPilot{});
    if (choosesCompensation()) m_compPilot.assign(pixels, CompPilot{});
    PassResult first = iterate(0, m_pilot.data(), autoSpp ? m_firstCuts.data() : nullptr,
                               m_compPilot.empty() ? nullptr : m_compPilot.data());
    m_pixelSpp = allocateSamples(m_pilot, cam.width, cam.height, a);
    if (!autoSpp) m_pilot = std::vector<PilotPixel>();
    if (index == 0) return first;
  }
  if (autoSpp) {
    const double pilotSeconds = index == 1 ? since(t) : 0.0;  // iteration 0's, rendered here
    std::vector<CutPilot> cuts(pixels);
    PassResult second = iterate(1, nullptr, cuts.data());
    // An iteration's VPLs and trees, in rays: about 40 per VPL (their light paths and the
    // build; 22 to 71 on the bundled and Bitterli scenes, against a camera sample's rays).
    const double fixedCost = 40.0 * double(m_last.vpls());
    // Brightness 0: the image's mean squared error (RMS, as the references are compared), while
    // the counts' shape below keeps the allocation's weights. By the allocation's brightness
    // the Cornell box took 17 samples: 13% more RMS cost at equal time than 8, 4% less relMSE
    // (docs/lightcuts.md, "Camera samples chosen per scene").
    CompChoiceInput comp;
    if (!m_compPilot.empty()) {
      comp.pixels = &m_compPilot;
      comp.kp = LightcutsSettings::kAutoCompensationPilot;
      comp.lo = 1;
      comp.hi = LightcutsSettings::kAutoCompensationMax;
    }
    m_sppChoice = chooseSpp(m_pilot, m_firstCuts, cuts, m_pixelSpp, m_settings.spp, cam.width, cam.height, 0.f, fixedCost,
                            LightcutsSettings::kAutoSppMin, LightcutsSettings::kAutoSppMax, comp);
    // The samples' variances and costs at the chosen compensation rays, for the allocation.
    if (!m_compPilot.empty() && m_sppChoice.compensationSamples > 0)
      applyCompensationChoice(m_pilot, m_compPilot, comp.kp, m_sppChoice.compensationSamples);
    a.spp = m_sppChoice.spp;
    a.minSpp = std::max(1, a.spp / 2);
    a.maxSpp = 8 * a.spp;
    m_pixelSpp = allocateSamples(m_pilot, cam.width, cam.height, a);
    m_pilot = std::vector<PilotPixel>();
    m_firstCuts = std::vector<CutPilot>();
    m_compPilot = std::vector<CompPilot>();
    // The chosen count is reported by the iterations that use it (from 2 on).
    if (index == 1) {
      m_last.pilotSeconds = pilotSeconds;
      return second;
    }
  }
  double pilotSeconds = since(t);
  PassResult r = iterate(index, nullptr);
  m_last.pilotSeconds = pilotSeconds;
  return r;
}

PassResult LightcutsRenderer::iterate(int index, PilotPixel* pilot, CutPilot* cutParts, CompPilot* compParts) {
  auto t0 = std::chrono::steady_clock::now();
  IterationStats st;
  const uint64_t passKey = uint64_t(index);
  const float clamp = m_schedule.bound(index + 1);
  st.clamp = clamp;
  VplSettings vs;
  vs.count = m_settings.vpls;
  vs.seed = m_settings.seed;
  vs.iteration = m_settings.sameVplSet ? 0 : passKey;
  const bool sampleDirect = m_settings.direct == LightcutsSettings::Direct::Sample;
  vs.directVpls = !sampleDirect;
  VplSet set = generateVpls(m_scene, m_tracer, vs);
  st.vplSeconds = since(t0);
  st.indirectVpls = set.indirect;

  auto t1 = std::chrono::steady_clock::now();
  uint64_t treeSeed = hashCombine(hashCombine(m_settings.seed, passKey), 0x7472656573ull);
  if (m_settings.treeSalt != 0) treeSeed = hashCombine(treeSeed, m_settings.treeSalt);
  for (int k = 0; k < kLightKinds; ++k) st.vplsByKind[k] = set.count(LightKind(k));
  LightTrees trees = buildLightTrees(std::move(set), treeSeed);
  st.treeBytes = trees.bytes();
  st.buildSeconds = since(t1);

  auto t2 = std::chrono::steady_clock::now();
  const Camera& cam = m_scene.camera;
  PassResult out;
  out.image = Image(cam.width, cam.height);
  using Aov = LightcutsSettings::Aov;
  if (m_settings.aov != Aov::None) m_aov = Image(cam.width, cam.height);
  ShadeContext ctx{m_scene, m_tracer, trees.view, CutSettings{}, m_settings.bruteForce, m_settings.compensate,
                   m_settings.compensationDepth, sampleDirect ? &m_direct : nullptr, m_settings.directSamples,
                   m_settings.nestedMaxCut, m_specular, &m_direct, compensationSamplesAt(index)};
  ctx.cut.errorRatio = m_settings.errorRatio;
  ctx.cut.maxCut = m_settings.maxCut;
  ctx.cut.clamp = clamp;
  ctx.cut.independentShadingReps = m_settings.independentShadingReps;
  int capacity = m_settings.maxCut + kLightKinds + 2;
  tbb::enumerable_thread_specific<std::vector<CutEntry>> heaps(
      [capacity] { return std::vector<CutEntry>(size_t(capacity)); });
  tbb::enumerable_thread_specific<ShadeCounts> counts;
  // Camera samples per pixel: spp, or with adaptive the pixel's own count (m_pixelSpp; the
  // pilot takes spp).
  const bool adaptive = !m_pixelSpp.empty();
  int maxSpp = m_settings.spp;
  if (adaptive)
    for (uint16_t k : m_pixelSpp) maxSpp = std::max(maxSpp, int(k));
  auto cutsFor = [this](int spp) { return m_settings.cutSamples > 0 ? std::min(m_settings.cutSamples, spp) : spp; };
  // Camera samples chosen for a lightcut, by reservoir sampling (uniform among the hits).
  const int maxCuts = cutsFor(maxSpp);
  tbb::enumerable_thread_specific<std::vector<ShadingPoint>> chosenSets(
      [maxCuts] { return std::vector<ShadingPoint>(size_t(maxCuts)); });
  tbb::enumerable_thread_specific<std::vector<RGB>> chosenBetas([maxCuts] { return std::vector<RGB>(size_t(maxCuts)); });
  // Several camera samples per pixel: their jitter, light points and gather directions are
  // stratified over the pixel.
  const int emissionSamples = m_emissionSamples;  // 0 where the mask is empty
  PixelStrata emissionStrata;
  emissionStrata.setup(std::max(1, emissionSamples));
  struct StrataBuffers {
    std::vector<Vec2f> values;
    std::vector<int> order;
    std::vector<float> sampleLum;  // the pilot: each sample's luminance
    std::vector<int> chosenSample;  // the pilot: the sample in each cut slot
    // The pilot with compParts: each sample's light besides its compensation (L_o), and its
    // two compensation rays' difference c_1 - c_2 (0 where it has none).
    std::vector<float> compRest, compDiff;
  };
  tbb::enumerable_thread_specific<StrataBuffers> strataBuffers([maxSpp, compParts] {
    const size_t comp = compParts ? size_t(maxSpp) : 0;
    return StrataBuffers{std::vector<Vec2f>(size_t(maxSpp) * PixelStrata::kPairs), std::vector<int>(size_t(maxSpp)),
                         std::vector<float>(size_t(maxSpp)), std::vector<int>(size_t(maxSpp)), std::vector<float>(comp),
                         std::vector<float>(comp)};
  });
  // Cut sharing in blocks of `share` x `share` pixels, each block shaded in one task.
  const int share = !m_settings.bruteForce && m_settings.independentShadingReps ? std::max(1, m_settings.cutShare) : 1;
  tbb::enumerable_thread_specific<SharedCut> sharedCuts([capacity] {
    SharedCut sc;
    sc.trees.resize(size_t(capacity));
    sc.refs.resize(size_t(capacity));
    return sc;
  });
  const bool sampledReps = m_settings.sampledReps;
  auto shadePixel = [&](int x, int y, SharedCut* shared) {
    if (x % m_settings.pixelStride != 0 || y % m_settings.pixelStride != 0) return PixelCount{};
    CutWorkspace ws{heaps.local().data(), capacity};
    ShadeCounts& n = counts.local();
    ShadingPoint* chosen = chosenSets.local().data();
    RGB* chosenBeta = chosenBetas.local().data();
    uint64_t rays0 = n.rays, cut0 = n.cutSum, nonFinite = 0;
    RGB sum{};
    uint64_t pixel = uint64_t(y) * uint64_t(cam.width) + uint64_t(x);
    Pcg32 repRng;
    if (sampledReps) {
      repRng = makeRng(m_settings.seed, passKey, pixel, kSampledRepStream);
      ws.repRng = &repRng;
    }
    const int spp = adaptive ? int(m_pixelSpp[pixel]) : m_settings.spp;
    const int cutsPerPixel = cutsFor(spp);
    // With emission samples here, the camera samples' directly seen light goes to `seen`.
    const bool split = emissionSamples > 0 && m_seesEmission[pixel];
    RGB seen{};
    Pcg32 pick = makeRng(m_settings.seed, passKey, pixel, kCutPickStream);
    const bool stratify = spp > 1;
    StrataBuffers& buffers = strataBuffers.local();
    Vec2f* strataValues = nullptr;
    if (stratify) {
      PixelStrata strata;
      strata.setup(spp);
      strata.fill(pick, spp, buffers.values.data(), buffers.order.data());
      strataValues = buffers.values.data();
    }
    int hits = 0;
    auto add = [&](RGB L) {
      if (isFinite(L))
        sum += L;
      else
        ++nonFinite;  // never enters the film
    };
    // The pilot: each sample's luminance (sampleLum) and the samples' rays; with compParts, the
    // variance its compensation rays average away and the rays of those after the first.
    const uint64_t pilotRays0 = n.rays;
    double compVariance = 0.0;
    uint64_t compExtraRays = 0;
    for (int s = 0; s < spp; ++s) {
      const float before = pilot ? luminance(sum) : 0.f;
      Pcg32 rng = makeRng(m_settings.seed, passKey, pixel, uint64_t(s));
      const Vec2f* st = stratify ? strataValues + s * PixelStrata::kPairs : nullptr;
      Ray ray = st ? cam.pixelRay(x, y, st[0], rng) : cam.jitteredRay(x, y, rng);
      // The camera path follows delta lobes and pass-through surfaces (mirrors, glass) to the
      // first vertex a cut can shade, with the throughput beta.
      RGB beta = rgb(1.f);
      bool shade = false, emission = true;
      const TracedBsdfSample* base = nullptr;  // at a coat's base: its traced sample (specularStep)
      // The sample's stratified light point, BSDF and gather directions, used once: at the
      // shaded point, or where a coat's direct light took them (specularStep).
      const Vec2f* shadeStrata = st ? st + 1 : nullptr;
      ShadingPoint sp;
      TracedBsdfSample next;
      const TracedBsdfSample* known = nullptr;
      for (int k = 0; k <= kMaxSpecularChain; ++k) {
        Hit hit;
        if (!closestHit(m_tracer, ray, known, hit, n)) {
          if (emission) (split && k == 0 ? seen : sum) += beta * seenDirectly(m_scene, ray, false, hit);
          break;
        }
        SurfacePoint surf = surfacePoint(m_scene, ray, hit);
        if (emission) (split && k == 0 ? seen : sum) += beta * surf.emitted(m_scene);
        sp = shadingPoint(m_scene, surf, hit, ray);
        if (sp.bsdf.isZero()) break;
        if (!ctx.specular) {
          shade = true;
          break;
        }
        float uLobe = rng.next(), u1 = rng.next(), u2 = rng.next();
        RGB direct{};
        SpecularStep step =
            specularStep(ctx, sp, ws, rng, n, uLobe, u1, u2, beta, ray, emission, direct, next, true, &shadeStrata);
        add(direct);
        if (step == SpecularStep::End) break;
        if (step == SpecularStep::Follow) {
          if (isBlack(beta) || !isFinite(beta)) break;
          if (next.sampled) known = &next;
          continue;
        }
        beta = beta / (1.f - sp.bsdf.deltaProb(sp.wo));  // the shadeable part, chosen with that probability
        shade = true;
        if (step == SpecularStep::ShadeBase) base = &next;
        break;
      }
      CompSplit compSplit;
      RGB shaded{};
      if (shade) {
        shaded = beta * shadeSample(ctx, sp, ws, rng, 0, n, shadeStrata, base, compParts ? &compSplit : nullptr);
        add(shaded);
      }
      if (pilot) buffers.sampleLum[size_t(s)] = luminance(sum) - before;
      if (compParts && pilot) {
        // The two rays' luminances, and the rest of the sample's light (its mean over them);
        // a sample whose light the film drops (non-finite) counts as one without compensation.
        const double l1 = double(luminance(beta * compSplit.first)), l2 = double(luminance(beta * compSplit.second));
        const bool counts = shade && isFinite(shaded) && std::isfinite(l1 - l2);
        const double rest = double(buffers.sampleLum[size_t(s)]) - (counts ? 0.5 * (l1 + l2) : 0.0);
        buffers.compRest[size_t(s)] = std::isfinite(rest) ? float(rest) : 0.f;
        buffers.compDiff[size_t(s)] = counts ? float(l1 - l2) : 0.f;
        if (counts) compVariance += 0.5 * (l1 - l2) * (l1 - l2);
        if (shade) compExtraRays += compSplit.extraRays;
      }
      if (!shade) continue;
      // Reservoir: the first cutsPerPixel hits, then hit k replaces one with probability
      // cutsPerPixel / k.
      int slot = hits < cutsPerPixel ? hits : int(pick.next() * float(hits + 1));
      ++hits;
      if (slot < cutsPerPixel) {
        chosen[slot] = sp;
        chosenBeta[slot] = beta;
        buffers.chosenSample[size_t(slot)] = s;
      }
    }
    const uint64_t pilotRays = n.rays - pilotRays0;
    int cuts = std::min(hits, cutsPerPixel);
    float weight = cuts > 0 ? float(hits) / float(cuts) : 0.f;
    RGB cutSum{};  // the cuts' light (for the pilot and autoSpp)
    for (int j = 0; j < cuts; ++j) {
      const float before = pilot ? luminance(sum) : 0.f;
      RGB L = cameraCut(ctx, chosen[j], ws, shared, cam.eye, n) * chosenBeta[j] * weight;
      add(L);
      if (isFinite(L)) cutSum += L;
      // Where every sample gets a cut (--cut-samples 0), a sample's cut is its own light too.
      if (pilot && cuts == hits) buffers.sampleLum[size_t(buffers.chosenSample[size_t(j)])] += luminance(sum) - before;
    }
    float cutPart = luminance(cutSum) / float(spp);  // the pixel's light that its samples do not average
    if (split) {
      Pcg32 er = makeRng(m_settings.seed, passKey, pixel, kEmissionStream);
      for (int e = 0; e < emissionSamples; ++e) {
        float jx = er.next(), jy = er.next();
        Ray ray = cam.pixelRay(x, y, emissionStrata.point(e, jx, jy), er);
        Hit hit;
        ++n.rays;
        ++n.emissionRays;
        bool found = m_tracer.intersect(ray, hit);
        seen += seenDirectly(m_scene, ray, found, hit);
      }
      out.image.at(x, y) = sum / float(spp) + seen / float(spp + emissionSamples);
      // What the camera sees directly here is mostly the emission samples': for the samples'
      // count it is like the cut, a part that more samples hardly change.
      cutPart += luminance(seen) / float(spp + emissionSamples);
    } else {
      out.image.at(x, y) = sum / float(spp);
    }
    // The cuts' and the emission samples' rays.
    if (cutParts) cutParts[pixel] = CutPilot{cutPart, float(n.rays - pilotRays0 - pilotRays)};
    if (compParts && pilot) {
      // The covariance of L_o and c_1 per sample: the mean of (L_o - its pixel mean)(c_1 - c_2),
      // n - 1 in the denominator (c_1 - c_2 has mean 0; centring L_o removes its mean's noise).
      const float* rest = buffers.compRest.data();
      const float* diff = buffers.compDiff.data();
      double mean = 0.0, cov = 0.0;
      for (int s = 0; s < spp; ++s) mean += double(rest[s]);
      mean /= double(spp);
      for (int s = 0; s < spp; ++s) cov += (double(rest[s]) - mean) * double(diff[s]);
      compParts[pixel] = CompPilot{float(compVariance / double(spp)), float(cov / double(std::max(1, spp - 1))),
                                   float(double(compExtraRays) / double(spp * std::max(1, ctx.compensationSamples - 1)))};
    }
    if (m_settings.aov == Aov::CutSize) m_aov.at(x, y) = rgb(cuts > 0 ? float(n.cutSum - cut0) / float(cuts) : 0.f);
    if (m_settings.aov == Aov::Samples) m_aov.at(x, y) = rgb(float(spp));
    if (pilot) {
      const float* lum = buffers.sampleLum.data();
      double mean = 0.0, m2 = 0.0;
      for (int s = 0; s < spp; ++s) mean += double(lum[s]);
      mean /= double(spp);
      for (int s = 0; s < spp; ++s) m2 += (double(lum[s]) - mean) * (double(lum[s]) - mean);
      pilot[pixel] = PilotPixel{float(m2 / double(std::max(1, spp - 1))), float(pilotRays) / float(spp),
                                luminance(out.image.at(x, y))};
    }
    return PixelCount{n.rays - rays0, nonFinite};
  };
  PixelCount count;
  if (share == 1) {
    count = parallelForPixels(cam.width, cam.height, [&](int x, int y) { return shadePixel(x, y, nullptr); });
  } else {
    count = parallelForPixels((cam.width + share - 1) / share, (cam.height + share - 1) / share, [&](int bx, int by) {
      SharedCut& shared = sharedCuts.local();
      shared.valid = false;
      PixelCount block;
      for (int y = by * share; y < std::min(cam.height, (by + 1) * share); ++y)
        for (int x = bx * share; x < std::min(cam.width, (bx + 1) * share); ++x) {
          PixelCount c = shadePixel(x, y, &shared);
          block.rays += c.rays;
          block.nonFinite += c.nonFinite;
        }
      return block;
    });
  }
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
  st.directRays = total.directRays;
  st.emissionRays = total.emissionRays;
  st.gatherPathRays = total.gatherPathRays;
  st.emissionPixels = m_emissionPixels;
  // Per shading point, as Walter 2005 reports it (sky and emitter hits have no cut).
  st.meanCut = total.shaded > 0 ? double(total.cutSum) / double(total.shaded) : 0.0;
  // autoSpp: an iteration that renders at the chosen count reports it.
  if (!pilot && !cutParts) {
    st.chosenSpp = m_sppChoice.spp;  // 0 where none was chosen
    st.chosenCompensationSamples = m_sppChoice.compensationSamples;
  }
  m_last = st;
  return out;
}

}  // namespace plc
