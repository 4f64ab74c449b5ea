#pragma once
// Upper bounds on what a cluster of VPLs can give a shading point (Walter 2005 sec. 4.1):
// error bound = I_cluster * M_ub * G_ub, with V_ub = 1; for glossy VPLs times the bound on
// their lobes (the cosine to the cone of lobe axes raised to the smallest exponent).
#include "core/bbox.h"
#include "core/cone.h"
#include "lightcuts/light_tree.h"
#include "lightcuts/vpl_shading.h"

namespace plc {

// Upper bound on cos(z axis of f, v) over every vector v in the box (vectors from the
// origin): in the frame, cos_max = z_max / sqrt(x_min^2 + y_min^2 + z_max^2), with x_min,
// y_min the smallest magnitudes over the box (0 where it spans the axis). The box in the
// frame is the rotated box's own bounding box: center +- |R| half-extent.
PLC_HOST_DEVICE PLC_FORCEINLINE float boxCosineBound(const Bounds3f& b, const Frame& f) {
  if (b.contains(Vec3f{0, 0, 0})) return 1.f;
  Vec3f c = b.center(), h = b.extent() * 0.5f;
  Vec3f lc = f.toLocal(c);
  Vec3f lh{fabsf(f.s.x) * h.x + fabsf(f.s.y) * h.y + fabsf(f.s.z) * h.z,
           fabsf(f.t.x) * h.x + fabsf(f.t.y) * h.y + fabsf(f.t.z) * h.z,
           fabsf(f.n.x) * h.x + fabsf(f.n.y) * h.y + fabsf(f.n.z) * h.z};
  Vec3f lo = lc - lh, hi = lc + lh;
  float xMin = (lo.x <= 0.f && hi.x >= 0.f) ? 0.f : minf(fabsf(lo.x), fabsf(hi.x));
  float yMin = (lo.y <= 0.f && hi.y >= 0.f) ? 0.f : minf(fabsf(lo.y), fabsf(hi.y));
  if (hi.z > 0.f) return hi.z / sqrtf(xMin * xMin + yMin * yMin + hi.z * hi.z);
  // Every vector points away from the axis: the largest cosine is that of the vector with
  // the least negative z and the widest sideways reach.
  float xMax = maxf(fabsf(lo.x), fabsf(hi.x)), yMax = maxf(fabsf(lo.y), fabsf(hi.y));
  float len = sqrtf(xMax * xMax + yMax * yMax + hi.z * hi.z);
  return len > 0.f ? hi.z / len : 1.f;
}

PLC_HOST_DEVICE PLC_FORCEINLINE float boxCosineBound(const Bounds3f& b, Vec3f axis) {
  return boxCosineBound(b, Frame::fromNormal(axis));
}

// cos(max(0, theta - thetaCone)) from cos(theta) and the cone's cosine: Walter's widening of
// a box bound by the half-angle of the cluster's normal cone.
PLC_HOST_DEVICE PLC_FORCEINLINE float widenCosine(float cosTheta, float cosCone) {
  if (cosTheta >= cosCone) return 1.f;
  float sinTheta = safeSqrt(1.f - cosTheta * cosTheta), sinCone = safeSqrt(1.f - cosCone * cosCone);
  return maxf(0.f, cosTheta * cosCone + sinTheta * sinCone);
}

// cos^e from a bound on cos: a high exponent magnifies the bound's rounding error, so the
// cosine gets a little slack first.
PLC_HOST_DEVICE PLC_FORCEINLINE float lobePowerBound(float cosBound, float exponent) {
  return powf(minf(1.f, cosBound + 2e-6f), exponent);
}

// What bounding needs of a receiver, computed once per shading point.
struct Receiver {
  const ShadingPoint* sp;
  Frame normal;  // the shading normal's frame
  Frame mirror;  // the mirror direction's frame (Phong glossy only)
  bool glossy;
  // Non-Phong BSDFs: f <= constant + microfacet * D(cos_h bound) (clusterErrorBound).
  bool phong;
  bool microfacet;
  Frame away;     // the frame of -wo (microfacet only)
  float cosO = 0.f, constant = 0.f, microfacetScale = 0.f;

  PLC_HOST_DEVICE static Receiver make(const ShadingPoint& sp) {
    Receiver r;
    r.sp = &sp;
    const Bsdf& b = sp.bsdf;
    r.normal = b.frame;
    r.glossy = b.hasGlossy();
    if (r.glossy) r.mirror = Frame::fromNormal(reflect(sp.wo, b.frame.n));
    r.phong = b.isPhong();
    r.microfacet = false;
    if (!r.phong) r.setupOther(sp);
    return r;
  }

  PLC_HOST_DEVICE PLC_NOINLINE void setupOther(const ShadingPoint& sp) {
    const Bsdf& b = sp.bsdf;
    cosO = dot(sp.wo, b.frame.n);
    if (b.type == BsdfType::Plastic)  // the base, with 1 - F(cos_i) <= 1
      constant = maxComponent(b.plasticBase()) * (1.f - fresnelDielectric(cosO, b.eta));
    if (b.type == BsdfType::RoughDiffuse) {  // Kd/pi (A + B tan theta_o)
      constant = maxComponent(b.kd) * kInvPi * orenNayarPeak(b.alpha, cosO);
      return;
    }
    if (!b.smooth() && !b.isDelta() && cosO > 0.f) {
      // Ks F D G1(wo) G1(wi) / (4 cos_o cos_i) with F <= 1 and G1(wi)/cos_i <= M.
      microfacet = true;
      away = Frame::fromNormal(-sp.wo);
      Vec3f lo = b.frame.toLocal(sp.wo);
      float g1 = 1.f / (1.f + microfacetLambda(b.dist, b.alpha, lo));
      microfacetScale = maxComponent(b.ks) * g1 * maskingOverCosineBound(b.dist, b.alpha) / (4.f * cosO);
    }
  }
};

// Bound on the cosine between f's axis and the incident directions from the cluster.
PLC_HOST_DEVICE PLC_FORCEINLINE float incidentCosineBound(const Cluster& c, LightKind kind, Vec3f x, const Frame& f) {
  if (kind == LightKind::Directional) {
    // Incident directions are -d over the cluster's directions d.
    Bounds3f neg{-c.box.hi, -c.box.lo};
    float byBox = boxCosineBound(neg, f);
    float byCone = widenCosine(clampf(-dot(c.cone.axis, f.n), -1.f, 1.f), c.cone.cosTheta);
    return minf(byBox, byCone);
  }
  Bounds3f toLights{c.box.lo - x, c.box.hi - x};
  return boxCosineBound(toLights, f);
}

// The material term's bound for the BSDF types other than Phong (Receiver::setupOther).
// cos_h = (cos_o + cos_i) / |wo + wi| is at most (cos_o + cosX) / sqrt(2 + 2 min(wo.wi)), and D
// grows with cos_h up to the distribution's peak (microfacetDBound).
PLC_HOST_DEVICE PLC_NOINLINE inline float otherMaterialBound(const Cluster& c, LightKind kind, const Receiver& rc,
                                                            float cosX) {
  const Bsdf& b = rc.sp->bsdf;
  float m = rc.constant;
  if (rc.microfacet) {
    float woDotWiMin = -incidentCosineBound(c, kind, rc.sp->p, rc.away);
    float den = 2.f + 2.f * woDotWiMin;
    float cosH = den > 1e-12f ? minf(1.f, (rc.cosO + cosX) / sqrtf(den) + 1e-6f) : 1.f;
    m += rc.microfacetScale * microfacetDBound(b.dist, b.alpha, cosH);
  }
  return m;
}

// Upper bound on max over channels of sum_{j in C} f_j G_j power_j (unoccluded), given that
// every light's power is at most its intensity in every channel.
PLC_HOST_DEVICE PLC_FORCEINLINE float clusterErrorBound(const Cluster& c, LightKind kind, const Receiver& rc, float clamp) {
  const ShadingPoint& sp = *rc.sp;
  const Bsdf& b = sp.bsdf;
  float cosX = incidentCosineBound(c, kind, sp.p, rc.normal);
  if (cosX <= 0.f) return 0.f;
  float g;
  if (kind == LightKind::Directional) {
    g = cosX;
  } else {
    float d2 = c.box.distanceSquared(sp.p);
    float cosY = 1.f;
    if ((kind == LightKind::Oriented || kind == LightKind::Glossy) && c.cone.cosTheta > -1.f) {
      // Oriented: the cosine to the VPLs' normals; glossy: to their lobe axes, whose lobe
      // cos^e, with the cluster's smallest exponent e, bounds every light's (cos_y <= 1).
      Bounds3f fromLights{sp.p - c.box.hi, sp.p - c.box.lo};
      cosY = widenCosine(boxCosineBound(fromLights, c.cone.axis), c.cone.cosTheta);
      if (cosY <= 0.f) return 0.f;
      if (kind == LightKind::Glossy) cosY = lobePowerBound(cosY, c.exponent);
    }
    if (kind == LightKind::Omni)
      g = d2 > 0.f ? cosX / d2 : kInfinity;  // exact point lights are never clamped
    else
      g = d2 > 0.f ? minf(cosX * cosY / d2, clamp) : clamp;
  }
  if (!rc.phong) return c.intensity * otherMaterialBound(c, kind, rc, cosX) * g;
  // Material bound: Kd/pi plus the Phong lobe at the best cosine to the mirror direction.
  RGB m = b.kd * kInvPi;
  if (rc.glossy) {
    float cosR = incidentCosineBound(c, kind, sp.p, rc.mirror);
    if (cosR > 0.f) m += b.ks * ((b.ns + 2.f) * kInv2Pi * lobePowerBound(cosR, b.ns));
  }
  return c.intensity * maxComponent(m) * g;
}

PLC_HOST_DEVICE PLC_FORCEINLINE float clusterErrorBound(const Cluster& c, LightKind kind, const ShadingPoint& sp, float clamp) {
  return clusterErrorBound(c, kind, Receiver::make(sp), clamp);
}

}  // namespace plc
