#pragma once
// The BSDF at one shading point: what every integrator (path tracer, light tracing, VPL
// shading, cut bounds) evaluates, samples and bounds. Kernel code: a plain struct and
// PLC_HOST_DEVICE functions.
//
// A BSDF is a sum of lobes: a diffuse lobe (Lambertian Kd) and a glossy lobe (the
// normalized modified Phong lobe f = Ks (Ns+2)/(2 pi) cos^Ns(angle to the mirror direction),
// Lafortune & Willems 1994, as SmallVCM defines it). Surfaces reflect on both sides; the
// frame's normal is the shading normal flipped to the side the light leaves toward.
//
// VPLs re-emit through the same interface (docs/lightcuts.md, "Full-BSDF VPLs"): a VPL left
// where light arrived from wIn emits f(wIn, w) cos in direction w. Its diffuse part is
// a cosine emitter with I0 = flux Kd/pi; its glossy part, glossyEmission(wIn), is a lobe
// about an axis with an exponent, whose value toward w is glossyLobe(axis, exponent, w), the
// very function eval uses. A later lobe (GGX) brings its own emission record and bound
// envelope: for the light tree, every glossy lobe must give, per VPL, an axis, a peak weight
// and an exponent e with value(w) <= peak * cos^e(axis, w).
#include "core/frame.h"
#include "core/rgb.h"
#include "core/sampling.h"

namespace plc {

// SmallVCM cuts the Phong lobe at a cosine of 1e-3 to avoid denormal powers.
constexpr float kPhongCutoff = 1e-3f;

// The glossy lobe's shape without its weight: (e+2)/(2 pi) cos^e(axis, w), 0 below the cutoff.
PLC_HOST_DEVICE PLC_INLINE float glossyLobe(Vec3f axis, float exponent, Vec3f w) {
  float c = dot(axis, w);
  return c > kPhongCutoff ? (exponent + 2.f) * kInv2Pi * powf(c, exponent) : 0.f;
}

// The glossy lobe of a BSDF as seen from one incident direction: value toward w is
// weight * glossyLobe(axis, exponent, w) on the frame's hemisphere.
struct GlossyEmission {
  Vec3f axis;
  float exponent;
  RGB weight;
};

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
  PLC_HOST_DEVICE bool hasDiffuse() const { return !plc::isBlack(kd); }
  PLC_HOST_DEVICE bool hasGlossy() const { return !plc::isBlack(ks); }

  // The diffuse lobe's value (the same for every pair of directions on the hemisphere).
  PLC_HOST_DEVICE RGB diffuseValue() const { return kd * kInvPi; }

  // The glossy lobe seen from wo (world, pointing away from the surface): its axis is the
  // mirror direction of wo. By reciprocity the same record serves light arriving from wo.
  PLC_HOST_DEVICE GlossyEmission glossyEmission(Vec3f wo) const {
    return GlossyEmission{reflect(wo, frame.n), ns, ks};
  }

  // f(wo, wi) for world directions pointing away from the surface.
  PLC_HOST_DEVICE RGB eval(Vec3f wo, Vec3f wi) const {
    float cosO = dot(wo, frame.n), cosI = dot(wi, frame.n);
    if (cosO <= 0.f || cosI <= 0.f) return RGB{};
    RGB f = diffuseValue();
    if (hasGlossy()) f += ks * glossyLobe(reflect(wo, frame.n), ns, wi);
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

// Veach's adjoint correction for shading normals (thesis sec. 5.3) on a light path: light
// arriving from wIn and leaving toward w at a surface with shading normal ns and geometric
// normal ng carries f(wIn, w) |wIn.ns| |w.ng| / |wIn.ng| (instead of the camera path's
// f |w.ns|). This returns the per-vertex constant |wIn.ns| / |wIn.ng|; the outgoing cosine is
// then the geometric one.
PLC_HOST_DEVICE PLC_INLINE float adjointShadingFactor(Vec3f wIn, Vec3f ns, Vec3f ng) {
  float cg = fabsf(dot(wIn, ng));
  return cg > 0.f ? fabsf(dot(wIn, ns)) / cg : 0.f;
}

}  // namespace plc
