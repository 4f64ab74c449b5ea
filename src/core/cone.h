#pragma once
// Bounding cones of directions: an axis and the cosine of the half-angle (-1: all directions).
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

}  // namespace plc
