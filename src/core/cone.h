#pragma once
// Bounding cones of directions: an axis and the cosine of the half-angle (-1: all directions).
#include <cstdint>

#include "core/math.h"

namespace plc {

struct DirectionCone {
  Vec3f axis{0, 0, 1};
  float cosTheta = 1.f;  // 1: the single direction `axis`; -1: the whole sphere

  PLC_HOST_DEVICE static DirectionCone sphere() { return DirectionCone{Vec3f{0, 0, 1}, -1.f}; }
  PLC_HOST_DEVICE bool isSphere() const { return cosTheta <= -1.f; }
  // Conservative containment of a unit direction (with slack for rounding).
  PLC_HOST_DEVICE bool contains(Vec3f w, float slack = 1e-5f) const { return dot(axis, w) >= cosTheta - slack; }
};

// Smallest cone containing both (pbrt-v4's Union of direction cones, re-derived).
PLC_HOST_DEVICE PLC_INLINE DirectionCone coneUnion(const DirectionCone& a, const DirectionCone& b) {
  if (a.isSphere() || b.isSphere()) return DirectionCone::sphere();
  float thetaA = acosf(clampf(a.cosTheta, -1.f, 1.f));
  float thetaB = acosf(clampf(b.cosTheta, -1.f, 1.f));
  float thetaD = angleBetween(a.axis, b.axis);
  if (thetaD + thetaB <= thetaA) return a;
  if (thetaD + thetaA <= thetaB) return b;
  float thetaO = 0.5f * (thetaA + thetaD + thetaB);
  if (thetaO >= kPi) return DirectionCone::sphere();
  // Rotate a's axis toward b's by thetaO - thetaA.
  float thetaR = thetaO - thetaA;
  Vec3f perp = b.axis - a.axis * dot(a.axis, b.axis);
  float pl = length(perp);
  if (!(pl > 1e-7f)) return DirectionCone::sphere();
  perp = perp * (1.f / pl);
  DirectionCone out;
  out.axis = normalize(a.axis * cosf(thetaR) + perp * sinf(thetaR));
  // Slack so that both input cones stay inside: a float cosine near 1 resolves angles only
  // to about 3e-4 rad, so lower it by a few ulps' worth as well.
  out.cosTheta = fmaxf(-1.f, cosf(fminf(thetaO * (1.f + 1e-5f) + 1e-6f, kPi)) - 2e-6f);
  return out;
}

// Octahedral encoding of a unit vector in two 16-bit signed-normalized values (Cigolle et
// al. 2014): the low half holds u, the high half v. Angular error below 1e-4 rad.
PLC_HOST_DEVICE PLC_INLINE uint32_t encodeOctahedral(Vec3f v) {
  float l1 = fabsf(v.x) + fabsf(v.y) + fabsf(v.z);
  float u = l1 > 0.f ? v.x / l1 : 1.f, w = l1 > 0.f ? v.y / l1 : 0.f;
  if (v.z < 0.f) {  // fold the lower hemisphere over the diagonals
    float fu = (1.f - fabsf(w)) * (u >= 0.f ? 1.f : -1.f);
    float fw = (1.f - fabsf(u)) * (w >= 0.f ? 1.f : -1.f);
    u = fu;
    w = fw;
  }
  auto q = [](float x) { return uint32_t(uint16_t(int16_t(lrintf(clampf(x, -1.f, 1.f) * 32767.f)))); };
  return q(u) | (q(w) << 16);
}

// The direction, not yet normalized (enough for a sign test: dot(w, it) > 0).
PLC_HOST_DEVICE PLC_FORCEINLINE Vec3f decodeOctahedralUnnormalized(uint32_t code) {
  float u = float(int16_t(uint16_t(code & 0xffffu))) * (1.f / 32767.f);
  float w = float(int16_t(uint16_t(code >> 16))) * (1.f / 32767.f);
  Vec3f v{u, w, 1.f - fabsf(u) - fabsf(w)};
  if (v.z < 0.f) {
    float x = (1.f - fabsf(w)) * (u >= 0.f ? 1.f : -1.f);
    float y = (1.f - fabsf(u)) * (w >= 0.f ? 1.f : -1.f);
    v.x = x;
    v.y = y;
  }
  return v;
}

PLC_HOST_DEVICE PLC_FORCEINLINE Vec3f decodeOctahedral(uint32_t code) { return normalize(decodeOctahedralUnnormalized(code)); }

}  // namespace plc
