#pragma once
// Materials and their BSDF: Lambertian Kd plus the normalized modified Phong lobe
// f = Ks (Ns+2)/(2 pi) cos^Ns(angle to the mirror direction) (Lafortune & Willems 1994),
// as SmallVCM defines it. Surfaces reflect on both sides; emission is front-side only.
#include "core/frame.h"
#include "core/rgb.h"
#include "core/sampling.h"

namespace plc {

struct Material {
  RGB kd;               // Lambertian albedo (multiplied by the texture when kdTexture >= 0)
  RGB ks;               // Phong lobe weight
  float ns = 1.f;       // Phong exponent
  RGB ke;               // emitted radiance, front face only
  int kdTexture = -1;   // index into Scene::textures
};

// The BSDF at one shading point, in the frame of the shading normal (flipped to the side
// the light leaves toward, since surfaces are two-sided).
struct Bsdf {
  Frame frame;
  RGB kd;
  RGB ks;
  float ns = 1.f;
  float diffuseProb = 1.f;  // probability of sampling the diffuse lobe

  PLC_HOST_DEVICE static Bsdf make(Vec3f shadingNormal, RGB kd, RGB ks, float ns) {
    Bsdf b;
    b.frame = Frame::fromNormal(shadingNormal);
    b.kd = kd;
    b.ks = ks;
    b.ns = ns;
    float wd = average(kd), ws = average(ks);
    b.diffuseProb = wd + ws > 0.f ? wd / (wd + ws) : 1.f;
    return b;
  }
  PLC_HOST_DEVICE bool isZero() const { return plc::isBlack(kd) && plc::isBlack(ks); }
  PLC_HOST_DEVICE bool hasGlossy() const { return !plc::isBlack(ks); }

  // f(wo, wi) for world directions pointing away from the surface.
  PLC_HOST_DEVICE RGB eval(Vec3f wo, Vec3f wi) const {
    float cosO = dot(wo, frame.n), cosI = dot(wi, frame.n);
    if (cosO <= 0.f || cosI <= 0.f) return RGB{};
    RGB f = kd * kInvPi;
    if (hasGlossy()) {
      float c = dot(reflect(wo, frame.n), wi);
      // SmallVCM cuts the lobe at 1e-3 to avoid denormal powers.
      if (c > 1e-3f) f += ks * ((ns + 2.f) * kInv2Pi * powf(c, ns));
    }
    return f;
  }

  PLC_HOST_DEVICE float pdf(Vec3f wo, Vec3f wi) const {
    float cosO = dot(wo, frame.n), cosI = dot(wi, frame.n);
    if (cosO <= 0.f || cosI <= 0.f) return 0.f;
    float p = diffuseProb * cosI * kInvPi;
    if (diffuseProb < 1.f) p += (1.f - diffuseProb) * phongLobePdf(dot(reflect(wo, frame.n), wi), ns);
    return p;
  }

  // Samples wi; returns false when the sample falls below the surface.
  PLC_HOST_DEVICE bool sample(Vec3f wo, float uLobe, float u1, float u2, Vec3f& wi, float& pdfOut) const {
    if (dot(wo, frame.n) <= 0.f) return false;
    if (uLobe < diffuseProb) {
      wi = frame.toWorld(sampleCosineHemisphere(u1, u2));
    } else {
      Frame lobe = Frame::fromNormal(reflect(wo, frame.n));
      wi = lobe.toWorld(samplePhongLobe(u1, u2, ns));
    }
    if (dot(wi, frame.n) <= 0.f) return false;
    pdfOut = pdf(wo, wi);
    return pdfOut > 0.f;
  }
};

}  // namespace plc
