#pragma once
// Upper bounds on what a cluster of VPLs can give a shading point (Walter 2005 sec. 4.1):
// error bound = I_cluster * M_ub * G_ub, with V_ub = 1.
#include "core/bbox.h"
#include "core/cone.h"
#include "lightcuts/light_tree.h"
#include "lightcuts/vpl_shading.h"

namespace plc {

// Upper bound on cos(axis, v) over every vector v in the box (vectors from the origin):
// in the axis frame, cos_max = z_max / sqrt(x_min^2 + y_min^2 + z_max^2), with x_min, y_min
// the smallest magnitudes over the box (0 where it spans the axis).
PLC_HOST_DEVICE PLC_INLINE float boxCosineBound(const Bounds3f& b, Vec3f axis) {
  if (b.contains(Vec3f{0, 0, 0})) return 1.f;
  Frame f = Frame::fromNormal(axis);
  Bounds3f r;
  for (int i = 0; i < 8; ++i) {
    Vec3f c{(i & 1) ? b.hi.x : b.lo.x, (i & 2) ? b.hi.y : b.lo.y, (i & 4) ? b.hi.z : b.lo.z};
    r.expand(f.toLocal(c));
  }
  float xMin = (r.lo.x <= 0.f && r.hi.x >= 0.f) ? 0.f : minf(fabsf(r.lo.x), fabsf(r.hi.x));
  float yMin = (r.lo.y <= 0.f && r.hi.y >= 0.f) ? 0.f : minf(fabsf(r.lo.y), fabsf(r.hi.y));
  if (r.hi.z > 0.f) return r.hi.z / sqrtf(xMin * xMin + yMin * yMin + r.hi.z * r.hi.z);
  // Every vector points away from the axis: the largest cosine is that of the vector with
  // the least negative z and the widest sideways reach.
  float xMax = maxf(fabsf(r.lo.x), fabsf(r.hi.x)), yMax = maxf(fabsf(r.lo.y), fabsf(r.hi.y));
  float len = sqrtf(xMax * xMax + yMax * yMax + r.hi.z * r.hi.z);
  return len > 0.f ? r.hi.z / len : 1.f;
}

// cos(max(0, theta - thetaCone)) from cos(theta) and the cone's cosine: Walter's widening of
// a box bound by the half-angle of the cluster's normal cone.
PLC_HOST_DEVICE PLC_INLINE float widenCosine(float cosTheta, float cosCone) {
  if (cosTheta >= cosCone) return 1.f;
  float sinTheta = safeSqrt(1.f - cosTheta * cosTheta), sinCone = safeSqrt(1.f - cosCone * cosCone);
  return maxf(0.f, cosTheta * cosCone + sinTheta * sinCone);
}

// Bound on the cosine between `axis` and the incident directions from the cluster.
PLC_HOST_DEVICE PLC_INLINE float incidentCosineBound(const Cluster& c, LightKind kind, Vec3f x, Vec3f axis) {
  if (kind == LightKind::Directional) {
    // Incident directions are -d over the cluster's directions d.
    Bounds3f neg{-c.box.hi, -c.box.lo};
    float byBox = boxCosineBound(neg, axis);
    float byCone = widenCosine(clampf(-dot(c.cone.axis, axis), -1.f, 1.f), c.cone.cosTheta);
    return minf(byBox, byCone);
  }
  Bounds3f toLights{c.box.lo - x, c.box.hi - x};
  return boxCosineBound(toLights, axis);
}

// Upper bound on max over channels of sum_{j in C} f_j G_j power_j (unoccluded), given that
// every light's power is at most its intensity in every channel.
PLC_HOST_DEVICE PLC_INLINE float clusterErrorBound(const Cluster& c, LightKind kind, const ShadingPoint& sp,
                                                   float clamp) {
  const Bsdf& b = sp.bsdf;
  float cosX = incidentCosineBound(c, kind, sp.p, b.frame.n);
  if (cosX <= 0.f) return 0.f;
  float g;
  if (kind == LightKind::Directional) {
    g = cosX;
  } else {
    float d2 = c.box.distanceSquared(sp.p);
    float cosY = 1.f;
    if (kind == LightKind::Oriented) {
      Bounds3f fromLights{sp.p - c.box.hi, sp.p - c.box.lo};
      cosY = widenCosine(boxCosineBound(fromLights, c.cone.axis), c.cone.cosTheta);
      if (cosY <= 0.f) return 0.f;
    }
    g = d2 > 0.f ? minf(cosX * cosY / d2, clamp) : clamp;
  }
  // Material bound: Kd/pi plus the Phong lobe at the best cosine to the mirror direction.
  RGB m = b.kd * kInvPi;
  if (b.hasGlossy()) {
    float cosR = incidentCosineBound(c, kind, sp.p, reflect(sp.wo, b.frame.n));
    if (cosR > 0.f) m += b.ks * ((b.ns + 2.f) * kInv2Pi * powf(cosR, b.ns));
  }
  return c.intensity * maxComponent(m) * g;
}

}  // namespace plc
