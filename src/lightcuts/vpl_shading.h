#pragma once
// What one VPL gives a shading point, before visibility: f * power * G with the geometry
// term clamped, G' = min(G, b) (instant radiosity's usual guard against the 1/d^2
// singularity). G includes the receiver cosine: oriented and glossy cos_x cos_y/d^2 (cos_y
// about the VPL's geometric normal), directional cos_x (no singularity, never clamped), omni
// cos_x/d^2 (the scene's point lights, exact: never clamped either, so that the clamp only
// ever removes what clamping compensation can recover). Glossy VPLs multiply by their lobe
// toward the receiver (material/bsdf.h), outside the clamp.
#include "accel/ray.h"
#include "core/cone.h"
#include "material/bsdf.h"
#include "lightcuts/light_tree.h"
#include "vpl/emission.h"

namespace plc {

// A camera-path vertex where the lightcut is evaluated.
struct ShadingPoint {
  Vec3f p;
  Vec3f ng;  // geometric normal on the side of wo
  Vec3f wo;  // toward the viewer
  Bsdf bsdf;
};

// Light leaves a surface VPL toward w only above its shading normal too (the BSDF's hemisphere).
PLC_HOST_DEVICE PLC_FORCEINLINE bool aboveShadingNormal(uint32_t shadingNormal, Vec3f w) {
  return shadingNormal == kFlatShadingNormal || dot(w, decodeOctahedralUnnormalized(shadingNormal)) > 0.f;
}

PLC_HOST_DEVICE PLC_FORCEINLINE RGB vplContribution(const ShadingPoint& sp, const Vpl& v, LightKind kind, float clamp) {
  Vec3f wi;
  float g;
  if (kind == LightKind::Directional) {
    wi = -v.n;
    g = dot(wi, sp.bsdf.frame.n);
  } else {
    Vec3f d = v.p - sp.p;
    float d2 = lengthSquared(d);
    if (!(d2 > 0.f)) return RGB{};
    float invD = 1.f / sqrtf(d2), invD2 = invD * invD;
    wi = d * invD;
    float cosX = dot(wi, sp.bsdf.frame.n);
    if (kind == LightKind::Oriented) {
      float cosY = -dot(wi, v.n);
      if (cosY <= 0.f || !aboveShadingNormal(v.shadingNormal, -wi)) return RGB{};
      g = minf(cosX * cosY * invD2, clamp);
    } else {
      g = cosX * invD2 * omniFalloff(v, -wi);  // point lights 1, spots their falloff
    }
  }
  if (g <= 0.f || dot(wi, sp.ng) <= 0.f) return RGB{};
  return sp.bsdf.eval(sp.wo, wi) * v.power * g;
}

// params: the scene's materials (vpl/emission.h), read by non-Phong lobes only.
PLC_HOST_DEVICE PLC_FORCEINLINE RGB vplContribution(const ShadingPoint& sp, const GlossyVpl& v, float clamp,
                                               const BsdfParams* params = nullptr) {
  Vec3f d = v.p - sp.p;
  float d2 = lengthSquared(d);
  if (!(d2 > 0.f)) return RGB{};
  float invD = 1.f / sqrtf(d2);
  Vec3f wi = d * invD;
  float cosY = -dot(wi, v.n);
  if (cosY <= 0.f || !aboveShadingNormal(v.shadingNormal, -wi)) return RGB{};
  float g = minf(dot(wi, sp.bsdf.frame.n) * cosY * (invD * invD), clamp);
  if (g <= 0.f || dot(wi, sp.ng) <= 0.f) return RGB{};
  RGB lobe = glossyVplLobe(v, params, -wi);
  if (isBlack(lobe)) return RGB{};
  return sp.bsdf.eval(sp.wo, wi) * v.power * lobe * g;
}

// Light j of a tree.
PLC_HOST_DEVICE PLC_FORCEINLINE RGB vplContribution(const ShadingPoint& sp, const LightTreeView& t, int32_t j, float clamp) {
  return t.kind == LightKind::Glossy ? vplContribution(sp, t.glossy[j], clamp, t.params)
                                      : vplContribution(sp, t.lights[j], t.kind, clamp);
}

// The shadow ray a VPL needs.
PLC_HOST_DEVICE PLC_FORCEINLINE Ray vplShadowRay(const ShadingPoint& sp, const Vpl& v, LightKind kind) {
  if (kind == LightKind::Directional) return spawnRay(sp.p, sp.ng, -v.n);
  return spawnShadowRay(sp.p, sp.ng, v.p, kind == LightKind::Oriented ? v.n : Vec3f{});
}

PLC_HOST_DEVICE PLC_FORCEINLINE Ray vplShadowRay(const ShadingPoint& sp, const LightTreeView& t, int32_t j) {
  if (t.kind == LightKind::Glossy) return spawnShadowRay(sp.p, sp.ng, t.glossy[j].p, t.glossy[j].n);
  return vplShadowRay(sp, t.lights[j], t.kind);
}

}  // namespace plc
