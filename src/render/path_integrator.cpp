#include "render/path_integrator.h"

#include "render/surface.h"

namespace plc {
namespace {

// One light sample by the scene's power distribution (next-event estimation), with the
// MIS weight against BSDF sampling for area and environment lights.
RGB sampleOneLight(const Scene& scene, const Tracer& tracer, const PathSettings& s, const SurfacePoint& sp,
                   Vec3f ng, const Bsdf& bsdf, Vec3f wo, Pcg32& rng, uint64_t& rays) {
  int li = sampleCdf(scene.lightCdf.data(), int(scene.lights.size()), rng.next());
  float pmf = scene.lightPmf[li];
  float u1 = rng.next(), u2 = rng.next();
  if (!(pmf > 0.f)) return RGB{};
  const LightRef& light = scene.lights[li];
  Vec3f wi;
  RGB radiance;     // incident radiance (or intensity / irradiance) before the pdf
  float pdf = pmf;  // solid-angle pdf for area/environment, the pmf otherwise
  bool mis = false;
  Ray shadow;
  switch (light.kind) {
    case LightRef::Area: {
      size_t tri = size_t(light.index);
      Vec2f b = sampleTriangleBarycentrics(u1, u2);
      Vec3f y = scene.pointAt(tri, b.x, b.y);
      Vec3f ny = scene.geometricNormal(tri);
      Vec3f d = y - sp.p;
      float dist2 = lengthSquared(d);
      if (!(dist2 > 0.f)) return RGB{};
      wi = d * (1.f / sqrtf(dist2));
      float cosL = -dot(wi, ny);
      if (cosL <= 0.f) return RGB{};  // emitters emit from the front face only
      pdf = pmf / scene.triangleArea(tri) * dist2 / cosL;
      radiance = scene.emission(tri, b.x, b.y);
      shadow = spawnShadowRay(sp.p, ng, y, ny);
      mis = true;
      break;
    }
    case LightRef::Point: {
      const PointLight& pl = scene.pointLights[light.index];
      Vec3f d = pl.position - sp.p;
      float dist2 = lengthSquared(d);
      if (!(dist2 > 0.f)) return RGB{};
      wi = d * (1.f / sqrtf(dist2));
      radiance = pl.intensity * (pl.falloff(-wi) / dist2);
      if (isBlack(radiance)) return RGB{};
      shadow = spawnShadowRay(sp.p, ng, pl.position, Vec3f{});
      break;
    }
    case LightRef::Directional: {
      const DirectionalLight& dl = scene.directionalLights[light.index];
      wi = -dl.sampleDirection(u1, u2, radiance);
      shadow = spawnRay(sp.p, ng, wi);
      break;
    }
    case LightRef::Environment: {
      float pdfW;
      if (!scene.environment.sampleFor(bsdf.frame.n, u1, u2, wi, pdfW)) return RGB{};
      pdf = pmf * pdfW;
      radiance = scene.environment.eval(wi);
      shadow = spawnRay(sp.p, ng, wi);
      mis = true;
      break;
    }
  }
  if (!(pdf > 0.f) || !bsdf.accepts(wi, ng)) return RGB{};
  RGB f = bsdf.eval(wo, wi);
  if (isBlack(f)) return RGB{};
  ++rays;
  if (tracer.occluded(shadow)) return RGB{};
  float w = (mis && s.bsdfSampling) ? powerHeuristic(pdf, bsdf.pdf(wo, wi)) : 1.f;
  return f * radiance * (fabsf(dot(wi, bsdf.frame.n)) * w / pdf);
}

// The path from `ray`; with `first`, its first hit is already known (not traced again), and
// `emission` false leaves out that hit's emission.
RGB pathRadianceImpl(const Scene& scene, const Tracer& tracer, const PathSettings& s, Ray ray, const Hit* first,
                     bool emission, Pcg32& rng, uint64_t& rays) {
  RGB L{}, beta = rgb(1.f);
  float prevPdf = 0.f;     // solid-angle pdf of the BSDF sample that made the current ray
  Vec3f prevN{};           // shading normal where that sample was taken
  bool prevDelta = false;  // that sample was a delta lobe: no light sample could find its hit
  for (int depth = 0;; ++depth) {
    Hit hit;
    bool found = true;
    if (depth == 0 && first) {
      hit = *first;
    } else {
      ++rays;
      found = tracer.intersect(ray, hit);
    }
    if (!found) {
      if (scene.hasEnvironment && (depth == 0 || s.bsdfSampling || prevDelta)) {
        float w = 1.f;
        if (depth > 0 && s.lightSampling && !prevDelta)
          w = powerHeuristic(prevPdf, scene.environmentPmf() * scene.environment.pdfFor(prevN, ray.d));
        L += beta * scene.environment.eval(ray.d) * w;
      }
      // A sun's disk: light samples stand for it after non-delta bounces (no MIS: the BSDF
      // sample leaves it to them).
      if (depth == 0 || prevDelta || !s.lightSampling) L += beta * scene.sunRadiance(ray.d);
      break;
    }
    SurfacePoint sp = surfacePoint(scene, ray, hit);
    const Material& m = scene.material(hit.prim);  // the shape's emission (a mixture's own)
    if (sp.frontFace && !isBlack(m.ke) && (depth > 0 || emission) && (depth == 0 || s.bsdfSampling || prevDelta)) {
      float w = 1.f;
      if (depth > 0 && s.lightSampling && !prevDelta) {
        float cosL = -dot(ray.d, sp.ng);
        float lightPdf = scene.areaLightPmf(hit.prim) / scene.triangleArea(hit.prim) * hit.t * hit.t / cosL;
        w = powerHeuristic(prevPdf, lightPdf);
      }
      L += beta * sp.emitted(scene) * w;
    }
    if (s.maxDepth >= 0 && depth >= s.maxDepth) break;

    Vec3f wo = -ray.d;
    Bsdf bsdf = surfaceBsdf(scene, sp, hit, wo);
    if (bsdf.isZero()) break;
    Vec3f ng = facingNormal(sp.ng, wo);
    if (s.lightSampling && !scene.lights.empty() && !bsdf.isDelta())
      L += beta * sampleOneLight(scene, tracer, s, sp, ng, bsdf, wo, rng, rays);

    float uLobe = rng.next(), u1 = rng.next(), u2 = rng.next();
    BsdfSample bs;
    if (!bsdf.sample(wo, uLobe, u1, u2, bs) || !sameSide(bs.wi, ng, bsdf.frame.n)) break;
    if (depth == 0 && bs.delta && s.firstNonDelta) break;
    beta *= bs.weight;
    if (isBlack(beta) || !isFinite(beta)) break;
    prevPdf = bs.pdf;
    prevN = bsdf.frame.n;
    prevDelta = bs.delta;
    // Russian roulette (pbrt-v3): survive with the throughput's largest component.
    if (depth >= 2) {
      float q = maxComponent(beta);
      if (q < 1.f) {
        if (rng.next() >= q) break;
        beta = beta / q;
      }
    }
    ray = spawnRay(sp.p, ng, bs.wi);
  }
  return L;
}

}  // namespace

RGB pathRadiance(const Scene& scene, const Tracer& tracer, const PathSettings& s, Ray ray, Pcg32& rng,
                 uint64_t& rays) {
  return pathRadianceImpl(scene, tracer, s, ray, nullptr, true, rng, rays);
}

RGB pathRadianceAtHit(const Scene& scene, const Tracer& tracer, const PathSettings& s, const Ray& ray, const Hit& hit,
                      bool emission, Pcg32& rng, uint64_t& rays) {
  return pathRadianceImpl(scene, tracer, s, ray, &hit, emission, rng, rays);
}

}  // namespace plc
