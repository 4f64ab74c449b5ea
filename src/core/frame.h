#pragma once
// Orthonormal frame around a unit normal (Duff et al. 2017, "Building an orthonormal basis, revisited").
#include "core/math.h"

namespace plc {

struct Frame {
  Vec3f s, t, n;

  PLC_HOST_DEVICE PLC_FORCEINLINE static Frame fromNormal(Vec3f n) {
    float sign = copysignf(1.f, n.z);
    float a = -1.f / (sign + n.z);
    float b = n.x * n.y * a;
    Frame f;
    f.s = Vec3f{1.f + sign * n.x * n.x * a, sign * b, -sign * n.x};
    f.t = Vec3f{b, sign + n.y * n.y * a, -n.y};
    f.n = n;
    return f;
  }
  PLC_HOST_DEVICE PLC_FORCEINLINE Vec3f toLocal(Vec3f v) const { return Vec3f{dot(v, s), dot(v, t), dot(v, n)}; }
  PLC_HOST_DEVICE PLC_FORCEINLINE Vec3f toWorld(Vec3f v) const { return s * v.x + t * v.y + n * v.z; }
};

}  // namespace plc
