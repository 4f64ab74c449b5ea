#pragma once
// Sampling routines (pdfs w.r.t. solid angle unless stated).
#include "core/frame.h"
#include "core/math.h"

namespace plc {

// Local frame, z up. pdf = cos(theta)/pi.
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleCosineHemisphere(float u1, float u2) {
  float r = sqrtf(u1);
  float phi = 2.f * kPi * u2;
  return Vec3f{r * cosf(phi), r * sinf(phi), safeSqrt(1.f - u1)};
}
PLC_HOST_DEVICE PLC_INLINE float cosineHemispherePdf(float cosTheta) { return cosTheta > 0.f ? cosTheta * kInvPi : 0.f; }

// pdf = 1/(4 pi).
PLC_HOST_DEVICE PLC_INLINE Vec3f sampleUniformSphere(float u1, float u2) {
  float z = 1.f - 2.f * u1;
  float r = safeSqrt(1.f - z * z);
  float phi = 2.f * kPi * u2;
  return Vec3f{r * cosf(phi), r * sinf(phi), z};
}

// Uniform point on the unit disk (concentric map, Shirley & Chiu 1997).
PLC_HOST_DEVICE PLC_INLINE Vec2f sampleConcentricDisk(float u1, float u2) {
  float a = 2.f * u1 - 1.f, b = 2.f * u2 - 1.f;
  if (a == 0.f && b == 0.f) return Vec2f{0.f, 0.f};
  float r, phi;
  if (fabsf(a) > fabsf(b)) {
    r = a;
    phi = (kPi / 4.f) * (b / a);
  } else {
    r = b;
    phi = (kPi / 2.f) - (kPi / 4.f) * (a / b);
  }
  return Vec2f{r * cosf(phi), r * sinf(phi)};
}

// Direction around the local z axis with pdf (n+1)/(2 pi) cos^n(alpha): the modified
// Phong lobe's own shape (Lafortune & Willems 1994).
PLC_HOST_DEVICE PLC_INLINE Vec3f samplePhongLobe(float u1, float u2, float exponent) {
  float cosA = powf(u1, 1.f / (exponent + 1.f));
  float sinA = safeSqrt(1.f - cosA * cosA);
  float phi = 2.f * kPi * u2;
  return Vec3f{sinA * cosf(phi), sinA * sinf(phi), cosA};
}
PLC_HOST_DEVICE PLC_INLINE float phongLobePdf(float cosAlpha, float exponent) {
  return cosAlpha > 0.f ? (exponent + 1.f) * kInv2Pi * powf(cosAlpha, exponent) : 0.f;
}

// Uniform barycentrics (b1, b2) on a triangle; the point is (1-b1-b2) v0 + b1 v1 + b2 v2.
PLC_HOST_DEVICE PLC_INLINE Vec2f sampleTriangleBarycentrics(float u1, float u2) {
  float su = sqrtf(u1);
  return Vec2f{1.f - su, u2 * su};
}

// Veach's power heuristic, beta = 2.
PLC_HOST_DEVICE PLC_INLINE float powerHeuristic(float pdfA, float pdfB) {
  float a = pdfA * pdfA, b = pdfB * pdfB;
  return a + b > 0.f ? a / (a + b) : 0.f;
}

// Binary search in a normalized CDF of n+1 entries (cdf[0] = 0, cdf[n] = 1): index i with
// cdf[i] <= u < cdf[i+1], skipping zero-probability entries.
PLC_HOST_DEVICE PLC_INLINE int sampleCdf(const float* cdf, int n, float u) {
  int lo = 0, hi = n;  // invariant: cdf[lo] <= u < cdf[hi]
  while (hi - lo > 1) {
    int mid = (lo + hi) / 2;
    if (cdf[mid] <= u)
      lo = mid;
    else
      hi = mid;
  }
  return lo;
}

}  // namespace plc
