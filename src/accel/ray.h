#pragma once
// Rays, hits, and robust spawning of secondary rays.
#include <cstdint>

#include "core/math.h"

namespace plc {

struct Ray {
  Vec3f o;
  Vec3f d;
  float tmax = kInfinity;
};

struct Hit {
  float t = kInfinity;
  uint32_t prim = 0;  // triangle index
  float b1 = 0, b2 = 0;  // barycentrics of vertices 1 and 2
};

// Offset scale for spawned rays: float positions carry an error proportional to their
// magnitude, so the offset grows with it (a few hundred ulps, never below 1e-5).
PLC_HOST_DEVICE PLC_FORCEINLINE float rayOffsetScale(Vec3f p) {
  return 2e-5f * (1.f + maxComponent(vabs(p)));
}

// Origin moved off the surface along the geometric normal, to the side of direction d.
PLC_HOST_DEVICE PLC_FORCEINLINE Vec3f offsetRayOrigin(Vec3f p, Vec3f ng, Vec3f d) {
  float eps = rayOffsetScale(p);
  return dot(d, ng) >= 0.f ? p + ng * eps : p - ng * eps;
}

PLC_HOST_DEVICE PLC_FORCEINLINE Ray spawnRay(Vec3f p, Vec3f ng, Vec3f d) {
  return Ray{offsetRayOrigin(p, ng, d), d, kInfinity};
}

// Shadow ray from p (surface normal ng) to the point q (surface normal nq, or zero for a
// point in space), stopping short of q by its own offset.
PLC_HOST_DEVICE PLC_FORCEINLINE Ray spawnShadowRay(Vec3f p, Vec3f ng, Vec3f q, Vec3f nq) {
  Vec3f d = q - p;
  Vec3f o = offsetRayOrigin(p, ng, d);
  Vec3f target = (nq.x == 0.f && nq.y == 0.f && nq.z == 0.f) ? q : offsetRayOrigin(q, nq, p - q);
  Vec3f dd = target - o;
  float len = length(dd);
  return Ray{o, dd * (1.f / len), len * (1.f - 1e-5f)};
}

}  // namespace plc
