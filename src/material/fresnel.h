#pragma once
// Fresnel reflectance of smooth interfaces (kernel code). Conventions as in pbrt and Mitsuba:
// cosI >= 0 is the cosine on the side the light arrives from, eta the relative index of
// refraction (the other side's over this side's).
#include "core/rgb.h"

namespace plc {

// Unpolarized reflectance of a dielectric interface; cosT receives the transmitted cosine
// (0 under total internal reflection, where the reflectance is 1).
PLC_HOST_DEVICE PLC_INLINE float fresnelDielectric(float cosI, float eta, float& cosT) {
  cosI = clampf(cosI, 0.f, 1.f);
  float sin2T = (1.f - cosI * cosI) / (eta * eta);
  if (sin2T >= 1.f) {
    cosT = 0.f;
    return 1.f;
  }
  cosT = sqrtf(1.f - sin2T);
  float rs = (cosI - eta * cosT) / (cosI + eta * cosT);
  float rp = (eta * cosI - cosT) / (eta * cosI + cosT);
  return 0.5f * (rs * rs + rp * rp);
}

PLC_HOST_DEVICE PLC_INLINE float fresnelDielectric(float cosI, float eta) {
  float cosT;
  return fresnelDielectric(cosI, eta, cosT);
}

// A thin sheet's reflectance, its internal reflections summed: 2F / (1 + F) for one face's
// Fresnel F (Mitsuba's thindielectric); the sheet lets the rest through straight.
PLC_HOST_DEVICE PLC_INLINE float thinSheetReflectance(float cosI, float eta) {
  float f = fresnelDielectric(cosI, eta);
  return f < 1.f ? 2.f * f / (1.f + f) : 1.f;
}

// The real index whose normal-incidence reflectance is f0 = ((eta - 1) / (eta + 1))^2, per
// channel (glTF's metals: a conductor with k = 0 reflecting the base colour head-on).
PLC_HOST_DEVICE PLC_INLINE float etaForReflectance(float f0) {
  float s = sqrtf(clampf(f0, 0.f, 0.999f));
  return (1.f + s) / (1.f - s);
}
PLC_HOST_DEVICE PLC_INLINE RGB etaForReflectance(RGB f0) {
  return RGB{etaForReflectance(f0.r), etaForReflectance(f0.g), etaForReflectance(f0.b)};
}

// Unpolarized reflectance of a conductor with complex index eta + i k (relative to the
// outside medium), exact (pbrt-v3 FrConductor, Mitsuba fresnelConductorExact).
PLC_HOST_DEVICE PLC_INLINE float fresnelConductor(float cosI, float eta, float k) {
  cosI = clampf(cosI, 0.f, 1.f);
  float c2 = cosI * cosI, s2 = 1.f - c2;
  float e2 = eta * eta, k2 = k * k;
  float t0 = e2 - k2 - s2;
  float a2b2 = sqrtf(maxf(0.f, t0 * t0 + 4.f * e2 * k2));
  float a = safeSqrt(0.5f * (a2b2 + t0));
  float t1 = a2b2 + c2, t2 = 2.f * cosI * a;
  float rs = t1 + t2 > 0.f ? (t1 - t2) / (t1 + t2) : 1.f;
  float t3 = c2 * a2b2 + s2 * s2, t4 = t2 * s2;
  float rp = t3 + t4 > 0.f ? rs * (t3 - t4) / (t3 + t4) : rs;
  return 0.5f * (rs + rp);
}

PLC_HOST_DEVICE PLC_INLINE RGB fresnelConductor(float cosI, RGB eta, RGB k) {
  return RGB{fresnelConductor(cosI, eta.r, k.r), fresnelConductor(cosI, eta.g, k.g), fresnelConductor(cosI, eta.b, k.b)};
}

// Refraction of w (pointing away from the surface, on the side of n) through an interface of
// relative index eta; cosT from fresnelDielectric. The result points away on the other side.
PLC_HOST_DEVICE PLC_INLINE Vec3f refract(Vec3f w, Vec3f n, float eta, float cosT) {
  float cosI = dot(w, n);
  return (-w) * (1.f / eta) + n * (cosI / eta - cosT);
}

// Hemispherical average of the dielectric reflectance, 2 * integral of F(cos) cos dcos
// (the "diffuse Fresnel reflectance" of plastic's internal scattering). Host and device;
// called once per material, not per shading point.
PLC_HOST_DEVICE PLC_INLINE float diffuseFresnelReflectance(float eta) {
  // Midpoint rule in cos^2 (dcos^2 = 2 cos dcos): smooth, so 512 steps give < 1e-5.
  const int n = 512;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    float c2 = (float(i) + 0.5f) / float(n);
    sum += double(fresnelDielectric(sqrtf(c2), eta));
  }
  return float(sum / n);
}

}  // namespace plc
