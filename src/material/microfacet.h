#pragma once
// Isotropic microfacet distributions (kernel code): GGX (Trowbridge-Reitz; Walter et al.
// 2007) and Beckmann, with the Smith masking function and sampling of the visible normals
// (Heitz 2018 for GGX; Heitz & d'Eon 2014 for Beckmann, inverted numerically as pbrt-v3
// does). Directions are in the local frame (z = the macro normal); alpha is the roughness
// (the RMS slope for Beckmann), as Mitsuba and pbrt define it.
#include "core/math.h"

namespace plc {

enum class Microfacet : uint8_t { GGX = 0, Beckmann = 1 };

constexpr float kSqrtPi = 1.77245385090551602730f;

PLC_HOST_DEVICE PLC_INLINE float microfacetD(Microfacet type, float alpha, Vec3f h) {
  float c2 = h.z * h.z;
  if (!(c2 > 0.f)) return 0.f;
  float a2 = alpha * alpha;
  if (type == Microfacet::GGX) {
    float d = c2 * (a2 - 1.f) + 1.f;
    return a2 / (kPi * d * d);
  }
  float tan2 = (1.f - c2) / c2;
  return expf(-tan2 / a2) / (kPi * a2 * c2 * c2);
}

// Smith's Lambda(w): G1 = 1 / (1 + Lambda).
PLC_HOST_DEVICE PLC_INLINE float microfacetLambda(Microfacet type, float alpha, Vec3f w) {
  float c2 = w.z * w.z;
  if (!(c2 > 0.f)) return kInfinity;
  float tan2 = maxf(0.f, (1.f - c2) / c2);
  if (type == Microfacet::GGX) return 0.5f * (sqrtf(1.f + alpha * alpha * tan2) - 1.f);
  if (tan2 == 0.f) return 0.f;
  float a = 1.f / (alpha * sqrtf(tan2));
  return 0.5f * (erff(a) - 1.f) + expf(-a * a) / (2.f * a * kSqrtPi);
}

// G1(w, h): 0 where w is on the back of the microfacet.
PLC_HOST_DEVICE PLC_INLINE float microfacetG1(Microfacet type, float alpha, Vec3f w, Vec3f h) {
  if (dot(w, h) * w.z <= 0.f) return 0.f;
  return 1.f / (1.f + microfacetLambda(type, alpha, w));
}

// Separable Smith shadowing-masking, G1(wo) G1(wi), as Mitsuba 0.6 uses it.
PLC_HOST_DEVICE PLC_INLINE float microfacetG(Microfacet type, float alpha, Vec3f wo, Vec3f wi, Vec3f h) {
  return microfacetG1(type, alpha, wo, h) * microfacetG1(type, alpha, wi, h);
}

// pbrt-v3's single-precision inverse error function (Giles 2010).
PLC_HOST_DEVICE PLC_INLINE float erfInv(float x) {
  x = clampf(x, -0.99999f, 0.99999f);
  float w = -logf((1.f - x) * (1.f + x)), p;
  if (w < 5.f) {
    w = w - 2.5f;
    p = 2.81022636e-08f;
    p = 3.43273939e-07f + p * w;
    p = -3.5233877e-06f + p * w;
    p = -4.39150654e-06f + p * w;
    p = 0.00021858087f + p * w;
    p = -0.00125372503f + p * w;
    p = -0.00417768164f + p * w;
    p = 0.246640727f + p * w;
    p = 1.50140941f + p * w;
  } else {
    w = sqrtf(w) - 3.f;
    p = -0.000200214257f;
    p = 0.000100950558f + p * w;
    p = 0.00134934322f + p * w;
    p = -0.00367342844f + p * w;
    p = 0.00573950773f + p * w;
    p = -0.0076224613f + p * w;
    p = 0.00943887047f + p * w;
    p = 1.00167406f + p * w;
    p = 2.83297682f + p * w;
  }
  return p * x;
}

// Slopes of the visible Beckmann normals for alpha = 1 seen from elevation cosThetaI
// (Heitz & d'Eon 2014, with pbrt-v3's Newton-bisection inversion of the slope CDF).
PLC_HOST_DEVICE PLC_INLINE void beckmannVisibleSlopes(float cosThetaI, float u1, float u2, float& sx, float& sy) {
  if (cosThetaI > 0.9999f) {
    float r = sqrtf(-logf(maxf(1e-30f, 1.f - u1)));
    float phi = 2.f * kPi * u2;
    sx = r * cosf(phi);
    sy = r * sinf(phi);
    return;
  }
  float sinThetaI = safeSqrt(1.f - cosThetaI * cosThetaI);
  float tanThetaI = sinThetaI / cosThetaI, cotThetaI = 1.f / tanThetaI;
  float a = -1.f, c = erff(cotThetaI);
  float x = maxf(u1, 1e-6f);
  float thetaI = acosf(cosThetaI);
  float fit = 1.f + thetaI * (-0.876f + thetaI * (0.4265f - 0.0594f * thetaI));
  float b = c - (1.f + c) * powf(1.f - x, fit);
  const float invSqrtPi = 1.f / kSqrtPi;
  float norm = 1.f / (1.f + c + invSqrtPi * tanThetaI * expf(-cotThetaI * cotThetaI));
  for (int it = 0; it < 10; ++it) {
    if (!(b >= a && b <= c)) b = 0.5f * (a + c);
    float inv = erfInv(b);
    float value = norm * (1.f + b + invSqrtPi * tanThetaI * expf(-inv * inv)) - x;
    float derivative = norm * (1.f - inv * tanThetaI);
    if (fabsf(value) < 1e-5f) break;
    if (value > 0.f)
      c = b;
    else
      a = b;
    b -= value / derivative;
  }
  sx = erfInv(b);
  sy = erfInv(2.f * maxf(u2, 1e-6f) - 1.f);
}

// A microfacet normal h distributed as D_wo(h) = G1(wo) max(0, wo.h) D(h) / wo.z (wo.z > 0):
// the anisotropic form below with both roughnesses alpha (the same operations).
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleVisibleNormal(Microfacet type, float ax, float ay, Vec3f wo, float u1, float u2);
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleVisibleNormal(Microfacet type, float alpha, Vec3f wo, float u1, float u2) {
  return sampleVisibleNormal(type, alpha, alpha, wo, u1, u2);
}

// The solid-angle pdf of wi = reflect(wo, h) for h from sampleVisibleNormal: D_wo(h) / (4 wo.h).
PLC_HOST_DEVICE PLC_INLINE float visibleNormalReflectionPdf(Microfacet type, float alpha, Vec3f wo, Vec3f h) {
  if (!(wo.z > 0.f)) return 0.f;
  return microfacetG1(type, alpha, wo, h) * microfacetD(type, alpha, h) / (4.f * wo.z);
}

// Anisotropic forms (Mitsuba's alphaU and alphaV; Heitz 2014): roughness ax along the local
// x axis (the frame's s, along dp/du) and ay along y. The isotropic functions above are these
// with ax = ay, kept apart so that isotropic materials evaluate exactly as before.
PLC_HOST_DEVICE PLC_INLINE float microfacetD(Microfacet type, float ax, float ay, Vec3f h) {
  float c2 = h.z * h.z;
  if (!(c2 > 0.f)) return 0.f;
  float e = h.x * h.x / (ax * ax) + h.y * h.y / (ay * ay);
  if (type == Microfacet::GGX) {
    float d = e + c2;
    return 1.f / (kPi * ax * ay * d * d);
  }
  return expf(-e / c2) / (kPi * ax * ay * c2 * c2);
}

// Smith's Lambda(w) with the roughness projected on w's azimuth.
PLC_HOST_DEVICE PLC_INLINE float microfacetLambda(Microfacet type, float ax, float ay, Vec3f w) {
  float c2 = w.z * w.z;
  if (!(c2 > 0.f)) return kInfinity;
  float t2 = (w.x * w.x * ax * ax + w.y * w.y * ay * ay) / c2;  // (alpha_phi tan theta)^2
  if (type == Microfacet::GGX) return 0.5f * (sqrtf(1.f + t2) - 1.f);
  if (t2 == 0.f) return 0.f;
  float a = 1.f / sqrtf(t2);
  return 0.5f * (erff(a) - 1.f) + expf(-a * a) / (2.f * a * kSqrtPi);
}

PLC_HOST_DEVICE PLC_INLINE float microfacetG1(Microfacet type, float ax, float ay, Vec3f w, Vec3f h) {
  if (dot(w, h) * w.z <= 0.f) return 0.f;
  return 1.f / (1.f + microfacetLambda(type, ax, ay, w));
}

PLC_HOST_DEVICE PLC_INLINE float visibleNormalReflectionPdf(Microfacet type, float ax, float ay, Vec3f wo, Vec3f h) {
  if (!(wo.z > 0.f)) return 0.f;
  return microfacetG1(type, ax, ay, wo, h) * microfacetD(type, ax, ay, h) / (4.f * wo.z);
}

// GGX: Heitz 2018, "Sampling the GGX Distribution of Visible Normals". Beckmann: stretch,
// sample the slopes for alpha = 1, rotate, unstretch (pbrt-v3).
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleVisibleNormal(Microfacet type, float ax, float ay, Vec3f wo, float u1, float u2) {
  if (type == Microfacet::GGX) {
    Vec3f vh = normalize(Vec3f{ax * wo.x, ay * wo.y, wo.z});
    float lensq = vh.x * vh.x + vh.y * vh.y;
    Vec3f t1 = lensq > 0.f ? Vec3f{-vh.y, vh.x, 0.f} * (1.f / sqrtf(lensq)) : Vec3f{1.f, 0.f, 0.f};
    Vec3f t2 = cross(vh, t1);
    float r = sqrtf(u1), phi = 2.f * kPi * u2;
    float p1 = r * cosf(phi), p2 = r * sinf(phi);
    float s = 0.5f * (1.f + vh.z);
    p2 = (1.f - s) * safeSqrt(1.f - p1 * p1) + s * p2;
    Vec3f nh = t1 * p1 + t2 * p2 + vh * safeSqrt(1.f - p1 * p1 - p2 * p2);
    return normalize(Vec3f{ax * nh.x, ay * nh.y, maxf(1e-6f, nh.z)});
  }
  Vec3f ws = normalize(Vec3f{ax * wo.x, ay * wo.y, wo.z});
  float sinT = safeSqrt(1.f - ws.z * ws.z);
  float cosPhi = sinT > 0.f ? ws.x / sinT : 1.f, sinPhi = sinT > 0.f ? ws.y / sinT : 0.f;
  float sx, sy;
  beckmannVisibleSlopes(ws.z, u1, u2, sx, sy);
  float tx = cosPhi * sx - sinPhi * sy;
  sy = sinPhi * sx + cosPhi * sy;
  sx = tx;
  return normalize(Vec3f{-ax * sx, -ay * sy, 1.f});
}

// The largest D(h) over h.z <= 1 with
// h.z <= cosUb, and over all h for cosUb = 1. GGX peaks at the normal for alpha <= 1 (else at
// grazing, alpha^2/pi); Beckmann for alpha^2 <= 1/2 (else at tan^2 = 2 alpha^2 - 1).
PLC_HOST_DEVICE PLC_INLINE float microfacetDBound(Microfacet type, float alpha, float cosUb) {
  float a2 = alpha * alpha;
  if (type == Microfacet::GGX) {
    if (a2 > 1.f) return a2 * kInvPi;
  } else if (a2 > 0.5f) {
    return 4.f * a2 * expf(1.f / a2 - 2.f) * kInvPi;
  }
  float c = clampf(cosUb, 0.f, 1.f);
  return microfacetD(type, alpha, Vec3f{safeSqrt(1.f - c * c), 0.f, c});
}

// The largest G1(w)/w.z over directions above the surface (an upper bound used by the
// light-tree material bound): 2/alpha for GGX and 2 sqrt(pi)/alpha for Beckmann in the
// grazing limit, at least the value at normal incidence (1).
PLC_HOST_DEVICE PLC_INLINE float maskingOverCosineBound(Microfacet type, float alpha) {
  float a = minf(alpha, 1.f);
  return (type == Microfacet::GGX ? 2.f : 2.f * kSqrtPi) / a;
}

}  // namespace plc
