#include "vpl/vpl_generator.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "core/cone.h"
#include "core/error.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "render/surface.h"
#include "vpl/emission.h"

namespace plc {
namespace {

constexpr uint64_t kPathStream = 0x4c69676874506174ull;   // "LightPat"
constexpr uint64_t kPilotStream = 0x50696c6f74506174ull;  // "PilotPat"
constexpr uint64_t kEnvironmentStream = 0x456e764469727321ull;  // "EnvDirs!"
constexpr uint64_t kSunStream = 0x53756e4469736b21ull;          // "SunDisk!"
constexpr int kMaxBounces = 256;

struct PathOutput {
  std::vector<Vpl>* oriented = nullptr;  // null: count only (pilot)
  std::vector<GlossyVpl>* glossy = nullptr;
  // The parameters of glossy lobes on surfaces whose BSDF varies per point (glTF's
  // metallic-roughness textures): lobe material scene.bsdfParams.size() + i is local[i]
  // (renumbered when the chunks are joined).
  std::vector<BsdfParams>* local = nullptr;
  size_t direct = 0, indirect = 0;
  bool directVpls = true;  // area lights leave a VPL where each path starts
};

bool same(RGB a, RGB b) { return a.r == b.r && a.g == b.g && a.b == b.b; }
// Field by field (the struct has padding): consecutive VPLs of one surface share an entry.
bool sameParams(const BsdfParams& a, const BsdfParams& b) {
  return a.type == b.type && a.distribution == b.distribution && a.nonlinear == b.nonlinear &&
         a.twoSided == b.twoSided && same(a.kd, b.kd) && same(a.ks, b.ks) && same(a.kt, b.kt) && a.ns == b.ns &&
         a.alpha == b.alpha && a.alphaV == b.alphaV && a.eta == b.eta && same(a.etaC, b.etaC) && same(a.kC, b.kC) &&
         a.disneyRoughness == b.disneyRoughness;
}

template <typename V>
void emit(std::vector<V>* out, const V& v) {
  if (out) out->push_back(v);
}

// The portal where the running sum of weight(portal) first exceeds x (x in [0, total)).
template <typename Weight>
const Portal* pickPortal(const Scene& scene, float x, const Weight& weight) {
  for (const Portal& p : scene.portals) {
    float wgt = weight(p);
    if (x < wgt) return &p;
    x -= wgt;
  }
  // Rounding: the last portal with any weight.
  for (size_t i = scene.portals.size(); i-- > 0;)
    if (weight(scene.portals[i]) > 0.f) return &scene.portals[i];
  return &scene.portals.back();
}

// Whether `ray` enters the interior through a portal before tmax.
bool entersThroughPortal(const Scene& scene, const Ray& ray, float tmax) {
  float t;
  for (const Portal& p : scene.portals)
    if (p.entersAt(ray.o, ray.d, tmax, t)) return true;
  return false;
}

// Whether light travelling along dir from outside reaches y, a point on a portal of normal n
// (into the interior): the ray from y back toward the light meets nothing, or only thin sheets
// of glass (ThinDielectric: a window pane, which lets light through without bending it),
// whose straight transmission then multiplies `through`. Any other surface occludes.
//
// `rng`, for a sky of one radiance everywhere: the ray back from y goes on through glass of
// any kind (panes, and glass that bends light) as the glass's sample() chooses, reflection
// included, its weight in `through`: whichever way it then leaves the scene, it finds the
// same radiance. So a pane also reflects into the portal the sky behind it on the interior's
// side, past the walls' rims (which a start on a disk facing the sky carries as well). A ray
// that enters the interior through a portal (or meets another surface) occludes: the light
// paths carry what the interior sends back out, and what comes in through another portal.
// Without `rng` (one direction of a sun or of a sky map, whose radiance toward another
// direction the path's pdf does not follow): panes' straight transmission alone.
bool reachesFromOutside(const Scene& scene, const Tracer& tracer, Vec3f y, Vec3f n, Vec3f dir, RGB& through,
                        Pcg32* rng = nullptr) {
  through = rgb(1.f);
  Ray ray = spawnRay(y, -n, -dir);
  if (!tracer.occluded(ray)) return true;
  for (int k = 0; k < 16; ++k) {
    Hit hit;
    const bool found = tracer.intersect(ray, hit);
    // Back into the interior through a portal: that portal's own paths carry this light.
    if (entersThroughPortal(scene, ray, found ? hit.t : kInfinity)) return false;
    if (!found) return true;
    SurfacePoint sp = surfacePoint(scene, ray, hit);
    const Vec3f wo = -ray.d;  // toward y, where the light goes
    Bsdf bsdf = surfaceBsdf(scene, sp, hit, wo);
    Vec3f wi = ray.d;  // straight on
    if (rng && isGlass(bsdf.type)) {
      float uLobe = rng->next(), u1 = rng->next(), u2 = rng->next();
      BsdfSample bs;
      if (!bsdf.sample(wo, uLobe, u1, u2, bs) || !sameSide(bs.wi, facingNormal(sp.ng, wo), bsdf.frame.n)) return false;
      wi = bs.wi;
      through *= bs.weight;
    } else if (bsdf.type == BsdfType::ThinDielectric) {
      through *= bsdf.straightTransmission(wo);
    } else {
      return false;
    }
    if (isBlack(through) || !isFinite(through)) return false;
    ray = spawnRay(sp.p, sp.ng, wi);
  }
  return false;
}

// Where a light path from an infinitely distant light starts: light travelling along dir,
// of irradiance e on a surface facing it, enters through a portal chosen by cross-section
// (uPick) at a point (u3, u4), counted only if one occlusion ray shows it reaching that point
// from outside; without portals it starts on a disk facing the light that covers the scene's
// bounding sphere (u3, u4). w: the path's share. False: no path.
bool startFromInfinity(const Scene& scene, const Tracer& tracer, Vec3f dir, RGB e, float uPick, float u3, float u4,
                       float w, Ray& ray, RGB& flux) {
  if (!scene.portals.empty()) {
    float section = scene.portalCrossSection(dir);
    if (!(section > 0.f)) return false;
    const Portal* p = pickPortal(scene, uPick * section, [&](const Portal& q) { return q.crossSection(dir); });
    Vec3f y = p->pointAt(u3, u4);
    RGB through;
    if (!reachesFromOutside(scene, tracer, y, p->n, dir, through)) return false;
    ray = spawnRay(y, p->n, dir);
    flux = e * through * (section * w);
    return true;
  }
  Vec3f c = scene.bounds.center();
  float r = std::max(scene.sceneRadius(), 1e-3f);
  Frame f = Frame::fromNormal(dir);
  Vec2f disk = sampleConcentricDisk(u3, u4);
  ray = Ray{c - dir * (1.01f * r) + (f.s * disk.x + f.t * disk.y) * r, dir, kInfinity};
  flux = e * (kPi * r * r * w);
  return true;
}

// One light path. `weight` is 1/(number of paths): each path's VPLs carry that share.
void traceLightPath(const Scene& scene, const Tracer& tracer, Pcg32& rng, float weight, PathOutput& out) {
  if (scene.lights.empty()) return;
  int li = sampleCdf(scene.lightCdf.data(), int(scene.lights.size()), rng.next());
  float pmf = scene.lightPmf[li];
  if (!(pmf > 0.f)) return;
  const LightRef& light = scene.lights[li];
  float w = weight / pmf;
  Ray ray;
  RGB flux;  // power carried by the path (W), already divided by the sampling pdfs
  Vec3f c = scene.bounds.center();
  float r = std::max(scene.sceneRadius(), 1e-3f);
  float u1 = rng.next(), u2 = rng.next(), u3 = rng.next(), u4 = rng.next();
  switch (light.kind) {
    case LightRef::Area: {
      size_t tri = size_t(light.index);
      Vec2f b = sampleTriangleBarycentrics(u1, u2);
      Vec3f y = scene.pointAt(tri, b.x, b.y);
      Vec3f ny = scene.geometricNormal(tri);
      RGB le = scene.emission(tri, b.x, b.y);
      float area = scene.triangleArea(tri);
      // Direct light: a cosine emitter with I0 = Le * A / pdf.
      if (out.directVpls) {
        emit(out.oriented, Vpl{y, ny, le * (area * w)});
        ++out.direct;
      }
      Vec3f d = Frame::fromNormal(ny).toWorld(sampleCosineHemisphere(u3, u4));
      ray = spawnRay(y, ny, d);
      flux = le * (kPi * area * w);  // Le cos / (pdf_A * cos/pi)
      break;
    }
    case LightRef::Point: {
      const PointLight& pl = scene.pointLights[light.index];
      if (pl.isSpot()) {
        // Uniform in the cutoff cone.
        float cosMax = cosf(pl.cutoff);
        Vec3f d = Frame::fromNormal(pl.spotAxis).toWorld(sampleUniformCone(u3, u4, cosMax));
        ray = Ray{pl.position, d, kInfinity};
        flux = pl.intensity * (pl.falloff(d) * uniformConeSolidAngle(cosMax) * w);
        if (isBlack(flux)) return;
        break;
      }
      ray = Ray{pl.position, sampleUniformSphere(u3, u4), kInfinity};
      flux = pl.intensity * (4.f * kPi * w);
      break;
    }
    case LightRef::Directional: {
      const DirectionalLight& dl = scene.directionalLights[light.index];
      // A sun with a disk: each path its own direction from the cone.
      RGB e;
      Vec3f dir = dl.sampleDirection(rng, e);
      if (!startFromInfinity(scene, tracer, dir, e, u1, u3, u4, w, ray, flux)) return;
      break;
    }
    case LightRef::Environment: {
      const EnvironmentLight& env = scene.environment;
      if (env.hasMap()) {
        // A direction by the map's importance, then a start point as for a directional
        // light: on a portal by its cross-section, or on a disk facing the direction.
        Vec3f toSky;
        float pdf;
        if (!env.sample(u1, u2, toSky, pdf)) return;
        RGB le = env.eval(toSky) / pdf;  // the irradiance this direction stands for
        float uPick = scene.portals.empty() ? 0.f : rng.next();  // u1 chose the direction
        if (!startFromInfinity(scene, tracer, -toSky, le, uPick, u3, u4, w, ray, flux)) return;
        break;
      }
      RGB le = env.radiance;
      if (!scene.portals.empty()) {
        // A point on a portal by area and a cosine-distributed direction into the interior;
        // the sky's direct light is the fixed set of portal VPLs (generateVpls).
        float area = scene.portalArea();
        const Portal* p = pickPortal(scene, u1 * area, [](const Portal& q) { return q.area; });
        Vec3f y = p->pointAt(u2, u3);
        float u5 = rng.next();
        Vec3f d = Frame::fromNormal(p->n).toWorld(sampleCosineHemisphere(u4, u5));
        RGB through;
        if (!reachesFromOutside(scene, tracer, y, p->n, d, through, &rng)) return;
        ray = spawnRay(y, p->n, d);
        flux = le * through * (kPi * area * w);  // L cos / (1/A * cos/pi)
        break;
      }
      // A direction toward the sky; the path starts on a disk facing it.
      // The direct sky light is a fixed set of stratified directions (generateVpls); the
      // path carries the sky's light to its first diffuse hit and beyond.
      Vec3f toSky = sampleUniformSphere(u1, u2);
      Frame f = Frame::fromNormal(toSky);
      Vec2f disk = sampleConcentricDisk(u3, u4);
      Vec3f o = c + toSky * (1.01f * r) + (f.s * disk.x + f.t * disk.y) * r;
      ray = Ray{o, -toSky, kInfinity};
      flux = le * (4.f * kPi * kPi * r * r * w);
      break;
    }
  }

  for (int bounce = 0; bounce < kMaxBounces; ++bounce) {
    Hit hit;
    if (!tracer.intersect(ray, hit)) break;
    SurfacePoint sp = surfacePoint(scene, ray, hit);
    Vec3f wo = -ray.d;  // toward where the light came from
    Bsdf bsdf = surfaceBsdf(scene, sp, hit, wo);
    if (bsdf.isZero()) break;
    Vec3f ng = facingNormal(sp.ng, wo);
    // Light transport with shading normals is not symmetric (Veach 1997 sec. 5.3): light
    // leaving toward w carries f(wo, w) |w.ng| times this factor, not f |w.ns|.
    float adjoint = adjointShadingFactor(wo, bsdf.frame.n, ng);
    uint32_t shadingNormal = !sp.smooth ? kFlatShadingNormal : encodeOctahedral(bsdf.frame.n);
    // The VPL re-emits the arriving flux with the whole BSDF but its delta lobes, one VPL per
    // lobe: I(w) = flux f(wo, w) |w.ng| adjoint. Pass-through surfaces (mirrors, glass, very
    // glossy metal) get none: the camera's paths follow them instead.
    if (bsdf.passThrough()) {
      // No VPL: the camera's paths follow this surface.
    } else if (!(dot(wo, bsdf.frame.n) > 0.f)) {
      // Light arriving below the shading normal (above the geometric one) is not reflected:
      // the BSDF is zero there, as eval() says for the camera's paths (and sample() ends
      // the path below).
    } else if (bsdf.isPhong()) {
      if (bsdf.hasDiffuse()) {
        emit(out.oriented, Vpl{sp.p, ng, flux * bsdf.diffuseValue() * adjoint, shadingNormal});
        ++out.indirect;
      }
      if (bsdf.hasGlossy()) {
        GlossyEmission ge = bsdf.glossyEmission(wo);
        emit(out.glossy, GlossyVpl{sp.p, ng, flux * ge.weight * adjoint, shadingNormal, ge.axis, ge.exponent});
        ++out.indirect;
      }
    } else {
      // One glossy VPL per non-delta lobe, its power the lobe's scale (vpl/emission.h). Its
      // lobe is evaluated with the material's parameters, or the point's where textures set
      // them (metallicRoughnessAt), as the camera's paths see them.
      uint32_t material = uint32_t(sp.material - scene.materials.data());  // a mixture's drawn component
      if (sp.material->metallicRoughness && out.glossy) {
        RGB kd;
        BsdfParams p = metallicRoughnessAt(scene, sp, hit, kd);  // finalized: its eta is the material's
        if (out.local->empty() || !sameParams(out.local->back(), p)) out.local->push_back(p);
        material = uint32_t(scene.bsdfParams.size() + out.local->size() - 1);
      }
      auto emitLobe = [&](RGB scale, EmissionLobe kind) {
        RGB power = flux * scale * adjoint;
        if (isBlack(power)) return;
        emit(out.glossy, GlossyVpl{sp.p, ng, power, shadingNormal, wo, 0.f, packLobe(kind, material)});
        ++out.indirect;
      };
      if (bsdf.type == BsdfType::RoughDiffuse) emitLobe(orenNayarEmissionScale(bsdf, wo), EmissionLobe::OrenNayar);
      if (bsdf.type == BsdfType::Plastic && !isBlack(bsdf.kd))
        emitLobe(plasticBaseEmissionScale(bsdf, wo), EmissionLobe::PlasticBase);
      if (bsdf.type != BsdfType::RoughDiffuse && !bsdf.smooth() && !isBlack(bsdf.ks))
        emitLobe(microfacetEmissionScale(bsdf, wo), EmissionLobe::Microfacet);
    }
    float uLobe = rng.next(), v1 = rng.next(), v2 = rng.next(), uRR = rng.next();
    BsdfSample bs;
    if (!bsdf.sample(wo, uLobe, v1, v2, bs, Transport::Importance) || !sameSide(bs.wi, ng, bsdf.frame.n)) break;
    // f |wi.ns| / pdf, turned into the light path's f |wi.ng| adjoint / pdf.
    float cosS = fabsf(dot(bs.wi, bsdf.frame.n));
    if (!(cosS > 0.f)) break;
    RGB ratio = bs.weight * (fabsf(dot(bs.wi, ng)) * adjoint / cosS);
    // Russian roulette on the path's albedo: survivors carry flux / q.
    float q = std::min(1.f, maxComponent(ratio));
    if (!(q > 0.f) || uRR >= q) break;
    flux = flux * ratio / q;
    ray = spawnRay(sp.p, ng, bs.wi);
  }
}

}  // namespace

VplSet generateVpls(const Scene& scene, const Tracer& tracer, const VplSettings& s) {
  VplSet set;
  set.params = scene.bsdfParams.data();
  // Point and directional lights are exact as single VPLs.
  for (const PointLight& pl : scene.pointLights)
    set.of(LightKind::Omni)
        .push_back(Vpl{pl.position, pl.spotAxis, pl.intensity, pl.isSpot() ? packSpot(pl.cutoff, pl.beam) : kFlatShadingNormal});
  // A sun with a disk: one direction of its cone per iteration (fresh each iteration, so
  // its soft shadows converge as iterations average).
  for (size_t i = 0; i < scene.directionalLights.size(); ++i) {
    const DirectionalLight& dl = scene.directionalLights[i];
    if (!s.directVpls) continue;
    Pcg32 rng = makeRng(s.seed, s.iteration, uint64_t(i), kSunStream);
    RGB e;
    Vec3f d = dl.sampleDirection(rng, e);
    set.of(LightKind::Directional).push_back(Vpl{Vec3f{}, d, e});
  }
  // The environment's direct light, a fixed count of stratified VPLs as Walter 2005 converts
  // environment maps: directional VPLs in equal-area cells of the sphere, jittered; or, with
  // portals, cosine VPLs of the sky's radiance on jittered grids across the portals.
  // A map's: directional VPLs by its importance, the stratified grid warped through its
  // distribution (with or without portals: the map is not uniform across a portal's
  // directions, which a cosine VPL would need).
  if (s.directVpls && scene.environmentLit()) {
    size_t m = s.environmentDirections > 0 ? s.environmentDirections : std::clamp<size_t>(s.count / 16, 64, 4096);
    Pcg32 rng = makeRng(s.seed, s.iteration, 0, kEnvironmentStream);
    const EnvironmentLight& env = scene.environment;
    if (env.hasMap()) {
      int g = std::max(1, int(std::lround(std::sqrt(double(m)))));
      for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
          float u1 = (float(i) + rng.next()) / float(g), u2 = (float(j) + rng.next()) / float(g);
          Vec3f toSky;
          float pdf;
          if (!env.sample(u1, u2, toSky, pdf)) continue;
          set.of(LightKind::Directional).push_back(Vpl{Vec3f{}, -toSky, env.eval(toSky) / (pdf * float(g * g))});
        }
    } else if (scene.portals.empty()) {
      int g = std::max(1, int(std::lround(std::sqrt(double(m)))));
      RGB e = scene.environment.radiance * (4.f * kPi / float(g * g));
      for (int i = 0; i < g; ++i)
        for (int j = 0; j < g; ++j) {
          Vec3f toSky = sampleUniformSphere((float(i) + rng.next()) / float(g), (float(j) + rng.next()) / float(g));
          set.of(LightKind::Directional).push_back(Vpl{Vec3f{}, -toSky, e});
        }
    } else {
      float total = scene.portalArea();
      for (const Portal& p : scene.portals) {
        // About m * area share points, in a grid shaped like the portal.
        double share = double(m) * p.area / total;
        double aspect = double(length(p.e1)) / std::max(double(length(p.e2)), 1e-30);
        int gu = std::max(1, int(std::lround(std::sqrt(share * aspect))));
        int gv = std::max(1, int(std::lround(share / gu)));
        RGB i0 = scene.environment.radiance * (p.area / float(gu * gv));  // L A / n: W/sr along n
        for (int i = 0; i < gu; ++i)
          for (int j = 0; j < gv; ++j) {
            Vec3f y = p.pointAt((float(i) + rng.next()) / float(gu), (float(j) + rng.next()) / float(gv));
            set.of(LightKind::Oriented).push_back(Vpl{y, p.n, i0});
          }
      }
    }
  }
  size_t exact = set.size();
  if (s.count <= exact) return set;

  // A pilot run estimates VPLs per path, so the path count gives about s.count VPLs in all.
  const int pilot = 1024;
  PathOutput counts;
  counts.directVpls = s.directVpls;
  for (int k = 0; k < pilot; ++k) {
    Pcg32 rng = makeRng(s.seed, s.iteration, uint64_t(k), kPilotStream);
    traceLightPath(scene, tracer, rng, 1.f, counts);
  }
  double perPath = double(counts.direct + counts.indirect) / pilot;
  if (perPath <= 0.0) return set;  // light never reaches a diffuse surface
  size_t paths = std::max<size_t>(1, size_t(double(s.count - exact) / perPath));
  float weight = 1.f / float(paths);

  // Paths in chunks, each chunk's VPLs appended in chunk order: the same set for any
  // thread count.
  const size_t chunk = 512;
  size_t chunks = (paths + chunk - 1) / chunk;
  std::vector<std::vector<Vpl>> oriented(chunks);
  std::vector<std::vector<GlossyVpl>> glossy(chunks);
  std::vector<std::vector<BsdfParams>> local(chunks);
  std::vector<size_t> indirect(chunks, 0);
  tbb::parallel_for(size_t(0), chunks, [&](size_t ci) {
    PathOutput out;
    out.directVpls = s.directVpls;
    out.oriented = &oriented[ci];
    out.glossy = &glossy[ci];
    out.local = &local[ci];
    for (size_t k = ci * chunk; k < std::min(paths, (ci + 1) * chunk); ++k) {
      Pcg32 rng = makeRng(s.seed, s.iteration, uint64_t(k), kPathStream);
      traceLightPath(scene, tracer, rng, weight, out);
    }
    indirect[ci] = out.indirect;
  });
  // Reserve first: growing by doubling would briefly hold up to twice the set.
  size_t no = set.of(LightKind::Oriented).size(), ng = set.glossy.size();
  for (size_t ci = 0; ci < chunks; ++ci) {
    no += oriented[ci].size();
    ng += glossy[ci].size();
  }
  set.of(LightKind::Oriented).reserve(no);
  set.glossy.reserve(ng);
  const uint32_t materials = uint32_t(scene.bsdfParams.size());
  size_t locals = 0;
  for (const auto& l : local) locals += l.size();
  if (locals > 0) {
    // packLobe keeps 30 bits of material index.
    if (materials + locals >= (size_t(1) << 30)) throw Error("too many VPLs on textured surfaces for one iteration");
    set.ownParams.reserve(materials + locals);
    set.ownParams = scene.bsdfParams;
  }
  for (size_t ci = 0; ci < chunks; ++ci) {
    auto& o = set.of(LightKind::Oriented);
    o.insert(o.end(), oriented[ci].begin(), oriented[ci].end());
    std::vector<Vpl>().swap(oriented[ci]);
    // Per-point lobe parameters: renumbered past those of the chunks before.
    if (!local[ci].empty()) {
      uint32_t offset = uint32_t(set.ownParams.size()) - materials;
      for (GlossyVpl& v : glossy[ci])
        if (lobeKind(v.lobe) != EmissionLobe::Phong && lobeMaterial(v.lobe) >= materials)
          v.lobe = packLobe(lobeKind(v.lobe), lobeMaterial(v.lobe) + offset);
      set.ownParams.insert(set.ownParams.end(), local[ci].begin(), local[ci].end());
      std::vector<BsdfParams>().swap(local[ci]);
    }
    set.glossy.insert(set.glossy.end(), glossy[ci].begin(), glossy[ci].end());
    std::vector<GlossyVpl>().swap(glossy[ci]);
    set.indirect += indirect[ci];
  }
  set.lightPaths = paths;
  return set;
}

}  // namespace plc
