#include "render/direct_light.h"

#include <cmath>

#include "core/sampling.h"

namespace plc {
namespace {

// A portal counts as a rectangle, sampled by solid angle, when its edges are orthogonal.
bool isRectangle(const Portal& q) { return fabsf(dot(q.e1, q.e2)) <= 1e-4f * length(q.e1) * length(q.e2); }

// A portal's solid angle from p, estimated from its centre: area |cos| / d^2, at most 2 pi.
float centreSolidAngle(const Portal& q, Vec3f p) {
  Vec3f d = q.pointAt(0.5f, 0.5f) - p;
  float d2 = lengthSquared(d);
  float cosQ = fabsf(dot(d, q.n)) / sqrtf(d2);
  return minf(2.f * kPi, q.area * cosQ / d2);
}

// How a portal looks from a point: its weight for the portal choice (the solid angle, exact
// for a rectangle, estimated from the centre otherwise) and, for a rectangle, its sampler.
struct PortalView {  // viewPortal sets every field that is read
  float weight;
  bool rect;
  SphericalRect sr;
};

// rect: isRectangle(q), which the caller knows.
PortalView viewPortal(const Portal& q, bool rect, Vec3f p) {
  PortalView v;
  v.weight = 0.f;
  v.rect = false;
  if (!(dot(p - q.corner, q.n) > 0.f)) return v;  // outside: the portal lets nothing in toward p
  if (rect && makeSphericalRect(q.corner, q.e1, q.e2, p, v.sr) && v.sr.solidAngle > 1e-7f) {
    v.rect = true;
    v.weight = v.sr.solidAngle;
    return v;
  }
  v.weight = centreSolidAngle(q, p);
  if (!(v.weight > 0.f)) v.weight = 0.f;
  return v;
}

// The views of every portal from one point, computed once per shading point (for up to
// kCachedPortals portals; beyond that, on demand).
constexpr int kCachedPortals = 8;
struct PortalViews {
  const std::vector<Portal>& portals;
  const char* rect;  // isRectangle per portal
  Vec3f p;
  // Left unset until viewPortal fills them: SphericalRect zeroes itself, and zeroing 8 of them
  // took 4% of estimate().
  union Slot {
    PortalView v;
    Slot() {}
  } cached[kCachedPortals];
  float total = 0.f;
  // compute false: nothing is computed (total 0), for a caller that does not sample portals.
  // (A local, not a std::optional: the optional's storage was zeroed at every call.)
  PortalViews(const std::vector<Portal>& q, const char* isRect, Vec3f at, bool compute)
      : portals(q), rect(isRect), p(at) {
    for (size_t i = 0; compute && i < portals.size(); ++i) {
      PortalView v = viewPortal(portals[i], rect[i] != 0, p);
      if (i < size_t(kCachedPortals)) cached[i].v = v;
      total += v.weight;
    }
  }
  PortalView operator[](size_t i) const {
    return i < size_t(kCachedPortals) ? cached[i].v : viewPortal(portals[i], rect[i] != 0, p);
  }
  // The solid-angle pdf of direction wi as the portal choice and the portal's sampler give it.
  float pdf(Vec3f wi) const {
    if (!(total > 0.f)) return 0.f;
    float sum = 0.f;
    for (size_t i = 0; i < portals.size(); ++i) {
      const Portal& q = portals[i];
      float t;
      if (!q.exitAt(p, wi, kInfinity, t)) continue;
      PortalView v = (*this)[i];
      if (!(v.weight > 0.f)) continue;
      sum += v.rect ? 1.f : v.weight * t * t / (q.area * fabsf(dot(wi, q.n)));
    }
    return sum / total;
  }
};

}  // namespace

DirectLighting::DirectLighting(const Scene& scene) : m_scene(scene), m_pmf(scene.lights.size(), 0.f) {
  double total = 0;
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    LightRef::Kind k = scene.lights[i].kind;
    if ((k == LightRef::Area || k == LightRef::Environment) && scene.lightPmf[i] > 0.f) {
      m_lights.push_back(int(i));
      total += double(scene.lightPmf[i]);
    }
  }
  m_cdf.push_back(0.f);
  double run = 0;
  for (int i : m_lights) {
    m_pmf[size_t(i)] = float(double(scene.lightPmf[size_t(i)]) / total);
    run += double(m_pmf[size_t(i)]);
    m_cdf.push_back(float(run));
    if (scene.lights[size_t(i)].kind == LightRef::Environment) m_environmentPmf = m_pmf[size_t(i)];
  }
  if (!m_lights.empty()) m_cdf.back() = 1.f;
  m_skyOnlyPortals = m_lights.size() == 1 && m_environmentPmf > 0.f && !scene.portals.empty();
  for (const Portal& q : scene.portals) m_portalRect.push_back(isRectangle(q) ? 1 : 0);
}

bool DirectLighting::skyByBsdf(Vec3f p) const {
  if (!m_skyOnlyPortals) return false;
  float total = 0.f;
  for (size_t i = 0; i < m_scene.portals.size(); ++i) {
    const Portal& q = m_scene.portals[i];
    Vec3f r = p - q.corner;
    float h = dot(r, q.n);  // the portal's normal faces the interior
    if (!(h > 0.f)) continue;
    float l1 = lengthSquared(q.e1), l2 = lengthSquared(q.e2);
    float u = dot(r, q.e1) / l1, v = dot(r, q.e2) / l2;
    float omega;
    if (m_portalRect[i] && u > 0.f && u < 1.f && v > 0.f && v < 1.f) {
      // Above the rectangle: at least the solid angle of the disk about p's foot that fits in it.
      float m = minf(minf(u, 1.f - u) * sqrtf(l1), minf(v, 1.f - v) * sqrtf(l2));
      omega = 2.f * kPi * (1.f - h / sqrtf(h * h + m * m));
    } else {
      omega = centreSolidAngle(q, p);  // beside it
    }
    total += omega;
    if (total >= kSkyByBsdfSolidAngle) return true;
  }
  return false;
}

RGB DirectLighting::estimate(const Tracer& tracer, const ShadingPoint& sp, Pcg32& rng, int samples, uint64_t& rays,
                             const Vec2f* strata, TracedBsdfSample* traced) const {
  if (traced) traced->reset();
  const Bsdf& bsdf = sp.bsdf;
  const Scene& scene = m_scene;
  RGB exact{};
  for (const DirectionalLight& dl : scene.directionalLights) {
    // A point-like sun exactly; a sun with a disk by one direction from its cone.
    RGB e;
    Vec3f wi = -dl.sampleDirection(rng, e);
    if (!bsdf.accepts(wi, sp.ng)) continue;
    RGB f = bsdf.eval(sp.wo, wi);
    if (isBlack(f)) continue;
    ++rays;
    if (!tracer.occluded(spawnRay(sp.p, sp.ng, wi))) exact += f * e * fabsf(dot(wi, bsdf.frame.n));
  }
  if (m_lights.empty() || samples <= 0) return exact;
  const bool portals = m_environmentPmf > 0.f && !scene.portals.empty();
  const PortalViews views(scene.portals, m_portalRect.data(), sp.p, portals);
  const EnvironmentLight& env = scene.environment;
  auto envPdf = [&](Vec3f wi) { return portals ? views.pdf(wi) : env.pdfFor(bsdf.frame.n, wi); };
  RGB sum{};
  for (int s = 0; s < samples; ++s) {
    float uLight = rng.next(), uPortal = rng.next(), u1 = rng.next(), u2 = rng.next();
    float uLobe = rng.next(), v1 = rng.next(), v2 = rng.next();
    if (strata && s == 0) {
      u1 = strata[0].x;
      u2 = strata[0].y;
      v1 = strata[1].x;
      v2 = strata[1].y;
    }

    // Light sample.
    int li = m_lights[size_t(sampleCdf(m_cdf.data(), int(m_lights.size()), uLight))];
    const LightRef& light = scene.lights[size_t(li)];
    float pmf = m_pmf[size_t(li)];
    Vec3f wi{};
    float pdf = 0.f;
    RGB radiance{};
    Ray shadow;
    if (light.kind == LightRef::Area) {
      size_t tri = size_t(light.index);
      Vec2f b = sampleTriangleBarycentrics(u1, u2);
      Vec3f y = scene.pointAt(tri, b.x, b.y);
      Vec3f ny = scene.geometricNormal(tri);
      Vec3f d = y - sp.p;
      float dist2 = lengthSquared(d);
      if (dist2 > 0.f) {
        wi = d * (1.f / sqrtf(dist2));
        float cosL = -dot(wi, ny);
        if (cosL > 0.f) {  // emitters emit from the front face only
          pdf = pmf / scene.triangleArea(tri) * dist2 / cosL;
          radiance = scene.emission(tri, b.x, b.y);
          shadow = spawnShadowRay(sp.p, sp.ng, y, ny);
        }
      }
    } else if (scene.portals.empty()) {
      if (env.sampleFor(bsdf.frame.n, u1, u2, wi, pdf)) {
        pdf *= pmf;
        radiance = env.eval(wi);
      }
      shadow = spawnRay(sp.p, sp.ng, wi);
    } else {
      // A portal by its weight from sp.p.
      float x = uPortal * views.total;
      for (size_t i = 0; i < scene.portals.size(); ++i) {
        const Portal& q = scene.portals[i];
        PortalView v = views[i];
        if (!(v.weight > 0.f)) continue;
        if (x >= v.weight && i + 1 < scene.portals.size()) {
          x -= v.weight;
          continue;
        }
        Vec3f y = v.rect ? sampleSphericalRect(v.sr, u1, u2) : q.pointAt(u1, u2);
        Vec3f d = y - sp.p;
        float dist2 = lengthSquared(d);
        if (!(dist2 > 0.f)) break;
        wi = d * (1.f / sqrtf(dist2));
        // The pdf of every portal the direction passes through (overlapping portals).
        pdf = pmf * envPdf(wi);
        radiance = env.eval(wi);
        shadow = spawnRay(sp.p, sp.ng, wi);
        break;
      }
    }
    if (pdf > 0.f && bsdf.accepts(wi, sp.ng)) {
      RGB f = bsdf.eval(sp.wo, wi);
      if (!isBlack(f)) {
        ++rays;
        if (!tracer.occluded(shadow))
          sum += f * radiance * (fabsf(dot(wi, bsdf.frame.n)) * powerHeuristic(pdf, bsdf.pdf(sp.wo, wi)) / pdf);
      }
    }

    // BSDF sample: what it finds of the same lights, weighted against the light sample.
    // A delta lobe's sample is left out: the camera path follows delta lobes (the renderer).
    BsdfSample bs;
    const bool last = traced && s + 1 == samples;
    if (last) {
      traced->sampled = true;
      traced->coat = bsdf.splitsCoat() && uLobe < bsdf.coatProb(sp.wo);  // the lobe sample() chooses
    }
    bool ok = bsdf.sample(sp.wo, uLobe, v1, v2, bs) && !isBlack(bs.weight);
    // For the light: non-delta directions above the geometric surface (or below it, where the
    // BSDF transmits). For the caller: any direction on the shading normal's side (what a
    // path follows).
    bool forLight = ok && !bs.delta && bsdf.accepts(bs.wi, sp.ng);
    bool forCaller = last && ok && sameSide(bs.wi, sp.ng, bsdf.frame.n);
    if (!forLight && !forCaller) continue;
    float pdfB = bs.pdf;
    RGB beta = bs.weight;
    wi = bs.wi;
    Ray ray = spawnRay(sp.p, sp.ng, wi);
    Hit hit;
    ++rays;
    bool found = tracer.intersect(ray, hit);
    if (forCaller) {
      traced->valid = true;
      traced->bs = bs;
      traced->ray = ray;
      traced->found = found;
      traced->hit = hit;
    }
    if (!forLight) continue;
    if (found) {
      int l = scene.triLightIndex[hit.prim];
      if (l < 0 || !(m_pmf[size_t(l)] > 0.f)) continue;
      Vec3f ny = scene.geometricNormal(hit.prim);
      float cosL = -dot(wi, ny);
      if (!(cosL > 0.f)) continue;
      float lightPdf = m_pmf[size_t(l)] / scene.triangleArea(hit.prim) * hit.t * hit.t / cosL;
      sum += beta * scene.emission(hit.prim, hit.b1, hit.b2) * powerHeuristic(pdfB, lightPdf);
    } else if (m_environmentPmf > 0.f) {
      float lightPdf = m_environmentPmf * envPdf(wi);
      sum += beta * env.eval(wi) * powerHeuristic(pdfB, lightPdf);
    }
  }
  return exact + sum / float(samples);
}

}  // namespace plc
