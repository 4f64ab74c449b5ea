#pragma once
// What one VPL gives a shading point, before visibility: f * power * G with the geometry
// term clamped, G' = min(G, b) (instant radiosity's usual guard against the 1/d^2
// singularity). G includes the receiver cosine: omni cos_x/d^2, oriented cos_x cos_y/d^2,
// directional cos_x (no singularity, never clamped).
#include "accel/ray.h"
#include "scene/material.h"
#include "vpl/vpl.h"

namespace plc {

// A camera-path vertex where the lightcut is evaluated.
struct ShadingPoint {
  Vec3f p;
  Vec3f ng;  // geometric normal on the side of wo
  Vec3f wo;  // toward the viewer
  Bsdf bsdf;
};

PLC_HOST_DEVICE PLC_INLINE RGB vplContribution(const ShadingPoint& sp, const Vpl& v, LightKind kind, float clamp) {
  Vec3f wi;
  float g;
  if (kind == LightKind::Directional) {
    wi = -v.n;
    g = dot(wi, sp.bsdf.frame.n);
  } else {
    Vec3f d = v.p - sp.p;
    float d2 = lengthSquared(d);
    if (!(d2 > 0.f)) return RGB{};
    wi = d * (1.f / sqrtf(d2));
    float cosX = dot(wi, sp.bsdf.frame.n);
    float cosY = kind == LightKind::Oriented ? -dot(wi, v.n) : 1.f;
    if (cosY <= 0.f) return RGB{};
    g = minf(cosX * cosY / d2, clamp);
  }
  if (g <= 0.f || dot(wi, sp.ng) <= 0.f) return RGB{};
  return sp.bsdf.eval(sp.wo, wi) * v.power * g;
}

// The shadow ray a VPL needs.
PLC_HOST_DEVICE PLC_INLINE Ray vplShadowRay(const ShadingPoint& sp, const Vpl& v, LightKind kind) {
  if (kind == LightKind::Directional) return spawnRay(sp.p, sp.ng, -v.n);
  return spawnShadowRay(sp.p, sp.ng, v.p, kind == LightKind::Oriented ? v.n : Vec3f{});
}

}  // namespace plc
