#pragma once
// Axis-aligned bounding box.
#include "core/math.h"

namespace plc {

struct Bounds3f {
  Vec3f lo{kInfinity, kInfinity, kInfinity};
  Vec3f hi{-kInfinity, -kInfinity, -kInfinity};

  PLC_HOST_DEVICE bool empty() const { return lo.x > hi.x || lo.y > hi.y || lo.z > hi.z; }
  PLC_HOST_DEVICE void expand(Vec3f p) {
    lo = vmin(lo, p);
    hi = vmax(hi, p);
  }
  PLC_HOST_DEVICE void expand(const Bounds3f& b) {
    lo = vmin(lo, b.lo);
    hi = vmax(hi, b.hi);
  }
  PLC_HOST_DEVICE Vec3f center() const { return (lo + hi) * 0.5f; }
  PLC_HOST_DEVICE Vec3f extent() const { return hi - lo; }
  PLC_HOST_DEVICE float diagonal() const { return empty() ? 0.f : length(hi - lo); }
  PLC_HOST_DEVICE bool contains(Vec3f p) const {
    return p.x >= lo.x && p.x <= hi.x && p.y >= lo.y && p.y <= hi.y && p.z >= lo.z && p.z <= hi.z;
  }
  PLC_HOST_DEVICE bool contains(const Bounds3f& b) const { return b.empty() || (contains(b.lo) && contains(b.hi)); }
  // Squared distance from p to the box (0 inside).
  PLC_HOST_DEVICE PLC_FORCEINLINE float distanceSquared(Vec3f p) const {
    float dx = maxf(maxf(lo.x - p.x, 0.f), p.x - hi.x);
    float dy = maxf(maxf(lo.y - p.y, 0.f), p.y - hi.y);
    float dz = maxf(maxf(lo.z - p.z, 0.f), p.z - hi.z);
    return dx * dx + dy * dy + dz * dz;
  }
};

}  // namespace plc
