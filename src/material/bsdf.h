#pragma once
// The BSDF at one shading point: what every integrator (path tracer, light tracing, VPL
// shading, cut bounds) evaluates, samples and bounds. Kernel code: plain structs and
// PLC_HOST_DEVICE functions, one switch on the material type, no virtual calls.
//
// Types (BsdfParams::type), with Mitsuba's definitions (docs/materials.md):
//   Phong          Lambertian Kd plus the normalized modified Phong lobe
//                  f = Ks (Ns+2)/(2 pi) cos^Ns(angle to the mirror direction) (Lafortune &
//                  Willems 1994, as SmallVCM defines it). Plain diffuse is Ks = 0.
//   Conductor      a metal: Fresnel of the complex index eta + i k times Ks; smooth (a mirror,
//                  alpha = 0) or rough with a GGX or Beckmann microfacet distribution
//                  (f = Ks F(wo.h) D G / (4 cos_o cos_i), Smith G, visible-normal sampling).
//   Plastic        a dielectric coat (index eta) over a diffuse base Kd: the coat reflects
//                  F Ks (smooth: a mirror; rough: microfacet), the base gives
//                  Kd' (1 - F(cos_i)) (1 - F(cos_o)) / (pi eta^2), Kd' = Kd / (1 - Fdr) or,
//                  `nonlinear`, Kd / (1 - Kd Fdr), Fdr the coat's internal diffuse reflectance.
//                  With disneyRoughness r >= 0 (Mitsuba's principled) the base is instead
//                  Disney's diffuse, added to the coat undimmed (Burley 2012):
//                  Kd/pi ((1 - F_i/2)(1 - F_o/2) + R (F_i + F_o + F_i F_o (R - 1))),
//                  F = (1 - cos)^5, R = 2 r (wi.h)^2 (disneyDiffuseShape).
//   Dielectric     smooth glass: Fresnel reflection (Ks) and refraction (Kt); radiance
//                  crossing it scales by 1/eta^2 (importance, on light paths, does not).
//   ThinDielectric a thin sheet: reflection 2F/(1+F) and straight transmission 1 - that.
//   RoughDielectric rough glass (Walter et al. 2007, Mitsuba's roughdielectric): with h the
//                  microfacet normal, reflection Ks F(wo.h) D G / (4 cos_o cos_i) and refraction
//                  Kt (1 - F) D G |wo.h| |wi.h| / (cos_o |cos_i| (wo.h + eta wi.h)^2) for radiance
//                  (times eta^2 for importance, as smooth glass); sampled by visible normals,
//                  the lobe chosen by F(wo.h). Both lobes are non-delta: eval and pdf hold for
//                  wi on either side (Bsdf::transmits).
//   RoughDiffuse   Oren-Nayar's qualitative model (pbrt's OrenNayar; Mitsuba's roughdiffuse
//                  with useFastApprox): f = Kd/pi (A + B max(0, cos(phi_i - phi_o)) sin a tan b),
//                  a, b the larger and smaller polar angle, sigma = alpha / sqrt(2).
// Smooth lobes are deltas: eval and pdf leave them out and sample() returns them with
// `delta` set, their weight in place of f cos / pdf.
//
// Frames: the frame's normal is the shading normal flipped to the side of wo, so that wo is
// always above. Reflection is two-sided unless the material says otherwise (Mitsuba's
// surfaces are one-sided unless wrapped in `twosided`; surfaceBsdf makes a one-sided
// material black from behind). For glass, which side wo is on chooses eta or 1/eta.
//
// VPLs re-emit through the same interface (docs/lightcuts.md, "Full-BSDF VPLs"): a VPL left
// where light arrived from wIn emits f(wIn, w) cos in direction w. For the Phong type its
// diffuse part is a cosine emitter with I0 = flux Kd/pi and its glossy part, glossyEmission(),
// a lobe about an axis with an exponent. Every other non-delta lobe is one glossy VPL whose
// value toward w is its whole f(wIn, w) / peak, at most 1 (vpl/emission_lobe.h).
#include "core/frame.h"
#include "core/rgb.h"
#include "core/sampling.h"
#include "material/fresnel.h"
#include "material/microfacet.h"

namespace plc {

// SmallVCM cuts the Phong lobe at a cosine of 1e-3 to avoid denormal powers.
constexpr float kPhongCutoff = 1e-3f;

// Below this roughness a microfacet lobe (a rough conductor, a rough plastic's coat) is "very
// glossy": the VPL integrators treat the surface as they treat a delta (camera and light
// paths pass through it by sampling, with next-event estimation at it; no VPL is left and no
// cut is evaluated there). A glossy VPL's lobe peaks at about 1 / (pi alpha^2) times a diffuse
// one's, outside the clamp, so on such surfaces VPLs are rare spikes: in the classroom
// (../shared/scenes/bitterli; chairs of plastic at alpha 0.05 and metal at 0.1) a single
// glossy VPL lit a pixel at 10^4 times its value, and such spikes were most of the image's
// error (docs/results.md, "Real interiors at equal time"). Both ways are unbiased, so the
// image does not jump at the threshold (tests/stat/material_test.cpp checks both sides).
constexpr float kVeryGlossyAlpha = 0.15f;

// The glossy lobe's shape without its weight: (e+2)/(2 pi) cos^e(axis, w), 0 below the cutoff.
PLC_HOST_DEVICE PLC_INLINE float glossyLobe(Vec3f axis, float exponent, Vec3f w) {
  float c = dot(axis, w);
  return c > kPhongCutoff ? (exponent + 2.f) * kInv2Pi * powf(c, exponent) : 0.f;
}

// The glossy lobe of a Phong BSDF as seen from one incident direction: value toward w is
// weight * glossyLobe(axis, exponent, w) on the frame's hemisphere.
struct GlossyEmission {
  Vec3f axis;
  float exponent;
  RGB weight;
};

enum class BsdfType : uint8_t {
  Phong = 0,
  Conductor = 1,
  Plastic = 2,
  Dielectric = 3,
  ThinDielectric = 4,
  RoughDiffuse = 5,
  RoughDielectric = 6
};

// Glass of any kind: smooth, thin or rough.
PLC_HOST_DEVICE PLC_INLINE bool isGlass(BsdfType t) {
  return t == BsdfType::Dielectric || t == BsdfType::ThinDielectric || t == BsdfType::RoughDielectric;
}

// Which quantity a path carries: camera paths radiance, light paths importance (flux). They
// differ only where light refracts (the 1/eta^2 of radiance).
enum class Transport : uint8_t { Radiance = 0, Importance = 1 };

// A material's BSDF parameters (Material holds them; textures are applied by the caller).
struct BsdfParams {
  BsdfType type = BsdfType::Phong;
  Microfacet distribution = Microfacet::GGX;
  bool nonlinear = false;  // plastic: Mitsuba's `nonlinear`
  bool twoSided = true;    // false: black from behind (not glass)
  RGB kd;                  // Phong and plastic: diffuse albedo
  RGB ks = RGB{};          // Phong lobe weight; the other types' specular reflectance scale
  RGB kt = RGB{1, 1, 1};   // dielectrics: specular transmittance scale
  float ns = 1.f;          // Phong exponent
  float alpha = 0.f;       // microfacet roughness; 0 is smooth (anisotropic: along dp/du)
  float alphaV = 0.f;      // anisotropic: the roughness along dp/dv (0: isotropic, alpha)
  float eta = 1.5f;        // dielectric and plastic: interior index over exterior index
  RGB etaC = RGB{0, 0, 0}, kC = RGB{1, 1, 1};  // conductor: complex index (0 + 1i: a perfect mirror)
  float fdrInternal = 0.f;  // plastic: the coat's internal diffuse Fresnel reflectance (finalize)
  float disneyRoughness = -1.f;  // plastic: >= 0, Disney's diffuse base of that roughness

  // Two microfacet roughnesses (alpha along dp/du, alphaV along dp/dv).
  PLC_HOST_DEVICE bool anisotropic() const {
    return type != BsdfType::Phong && type != BsdfType::RoughDiffuse && alpha > 0.f && alphaV > 0.f && alphaV != alpha;
  }
  // Glass of any kind: two sides by nature (a one-sided material is black from behind).
  PLC_HOST_DEVICE bool glass() const { return isGlass(type); }

  // Derived values, computed once on the host when the material is made.
  void finalize() {
    if (type == BsdfType::Plastic) fdrInternal = diffuseFresnelReflectance(1.f / eta);
  }
};

// Oren-Nayar's A + B max(0, cos(phi_i - phi_o)) sin a tan b for roughness alpha (sigma =
// alpha / sqrt 2), local directions, both up; symmetric in them.
PLC_HOST_DEVICE PLC_INLINE float orenNayarShape(float alpha, Vec3f lo, Vec3f li) {
  float s2 = 0.5f * alpha * alpha;  // sigma^2
  float a = 1.f - s2 / (2.f * (s2 + 0.33f)), b = 0.45f * s2 / (s2 + 0.09f);
  float sinO = safeSqrt(1.f - lo.z * lo.z), sinI = safeSqrt(1.f - li.z * li.z);
  float cosPhi = 0.f;
  if (sinO > 1e-4f && sinI > 1e-4f) cosPhi = maxf(0.f, (lo.x * li.x + lo.y * li.y) / (sinO * sinI));
  // sin(max angle) tan(min angle): the larger angle has the smaller cosine.
  float sinA, tanB;
  if (li.z < lo.z) {
    sinA = sinI;
    tanB = sinO / lo.z;
  } else {
    sinA = sinO;
    tanB = sinI / li.z;
  }
  return a + b * cosPhi * sinA * tanB;
}

// The largest orenNayarShape with one direction fixed at polar cosine c: whichever angle is
// the smaller, sin a tan b <= tan(theta_c), so A + B tan(theta_c).
PLC_HOST_DEVICE PLC_INLINE float orenNayarPeak(float alpha, float c) {
  float s2 = 0.5f * alpha * alpha;
  float a = 1.f - s2 / (2.f * (s2 + 0.33f)), b = 0.45f * s2 / (s2 + 0.09f);
  c = maxf(c, 1e-4f);
  return a + b * safeSqrt(1.f - c * c) / c;
}

// Disney's diffuse shape (Burley 2012, as Mitsuba 3's principled evaluates it) for roughness
// r, local directions, both up: (1 - F_o/2)(1 - F_i/2) + R (F_o + F_i + F_o F_i (R - 1)) with
// F = (1 - cos)^5 and R = 2 r (h.wi)^2, h the half vector; symmetric in the two.
PLC_HOST_DEVICE PLC_INLINE float schlickWeight(float c) {
  float m = clampf(1.f - c, 0.f, 1.f), m2 = m * m;
  return m2 * m2 * m;
}
PLC_HOST_DEVICE PLC_INLINE float disneyDiffuseShape(float r, Vec3f lo, Vec3f li) {
  float fo = schlickWeight(lo.z), fi = schlickWeight(li.z);
  Vec3f h = lo + li;
  float l2 = lengthSquared(h);
  float cd = l2 > 0.f ? dot(h, li) / sqrtf(l2) : 0.f;
  float rr = 2.f * r * cd * cd;
  return (1.f - 0.5f * fo) * (1.f - 0.5f * fi) + rr * (fo + fi + fo * fi * (rr - 1.f));
}
// The largest disneyDiffuseShape with one direction fixed at polar cosine c: linear in the
// other's F (in [0, 1]) and growing in R (at most 2r), so the larger of its ends at R = 2r.
PLC_HOST_DEVICE PLC_INLINE float disneyDiffusePeak(float r, float c) {
  float f = schlickWeight(c), rr = 2.f * r;
  return maxf((1.f - 0.5f * f) + rr * f, 0.5f * (1.f - 0.5f * f) + rr * (1.f + f * rr));
}

struct BsdfSample {
  Vec3f wi;
  RGB weight;          // f |cos_i| / pdf, or a delta lobe's weight
  float pdf = 0.f;     // solid-angle pdf (non-delta samples; includes the lobe choice)
  bool delta = false;  // a smooth lobe: no pdf, no MIS, nothing for eval to find
};

struct Bsdf {
  Frame frame;
  RGB kd;
  RGB ks;
  float ns = 1.f;
  float diffuseProb = 1.f;  // Phong: probability of sampling the diffuse lobe
  BsdfType type = BsdfType::Phong;
  Microfacet dist = Microfacet::GGX;
  bool nonlinear = false;  // plastic: Mitsuba's `nonlinear` (beside the type: 128 bytes in all)
  float alpha = 0.f;
  float alphaY = 0.f;  // anisotropic: the roughness along the frame's t (0: isotropic)
  float eta = 1.f;  // dielectric: the other side's index over wo's side's; plastic: the coat's
  RGB kt;
  RGB etaC, kC;
  float specWeight = 0.f;  // plastic: Mitsuba's specular sampling weight
  float fdr = 0.f;         // plastic: internal diffuse Fresnel reflectance
  float disney = -1.f;     // plastic: Disney's diffuse base of this roughness (>= 0), or none

  // The Phong BSDF (the type of every material before the microfacet types).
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

  // Any type: normal flipped toward wo already; kd already textured; woOnFront says which
  // side of the surface wo is on (glass only). An anisotropic roughness needs `tangent` (dp/du,
  // where the surface has texture coordinates): the frame's s follows it.
  PLC_HOST_DEVICE static Bsdf make(Vec3f shadingNormal, const BsdfParams& p, RGB kd, bool woOnFront,
                                   const Vec3f* tangent = nullptr) {
    if (p.type == BsdfType::Phong) return make(shadingNormal, kd, p.ks, p.ns);
    Bsdf b;
    b.frame = Frame::fromNormal(shadingNormal);
    b.type = p.type;
    b.dist = p.distribution;
    b.alpha = p.alpha;
    if (p.anisotropic()) {
      b.alphaY = p.alphaV;
      if (tangent) {
        Vec3f s = *tangent - shadingNormal * dot(*tangent, shadingNormal);
        float l2 = lengthSquared(s);
        if (l2 > 1e-20f) {
          b.frame.s = s * (1.f / sqrtf(l2));
          b.frame.t = cross(shadingNormal, b.frame.s);
        }
      }
    }
    b.ks = p.ks;
    b.kt = p.kt;
    b.etaC = p.etaC;
    b.kC = p.kC;
    b.nonlinear = p.nonlinear;
    b.diffuseProb = 0.f;
    if (p.type == BsdfType::RoughDiffuse) {
      b.kd = kd;
      return b;
    }
    if (p.type == BsdfType::Plastic) {
      b.kd = kd;
      b.eta = p.eta;
      b.fdr = p.fdrInternal;
      b.disney = p.disneyRoughness;
      float wd = average(kd), ws = average(p.ks);
      b.specWeight = wd + ws > 0.f ? ws / (wd + ws) : 0.f;
    } else if (p.type == BsdfType::Dielectric || p.type == BsdfType::RoughDielectric) {
      b.eta = woOnFront ? p.eta : 1.f / p.eta;
    } else if (p.type == BsdfType::ThinDielectric) {
      b.eta = p.eta;  // a sheet: air on both sides
    }
    return b;
  }

  PLC_HOST_DEVICE bool smooth() const { return alpha == 0.f; }
  // Two roughnesses (alpha along the frame's s, alphaY along t). The VPL integrators pass such
  // a surface through (no VPL's lobe or cut bound handles the anisotropy).
  PLC_HOST_DEVICE bool anisotropic() const { return alphaY > 0.f; }
  // The microfacet distribution's terms, isotropic or not.
  PLC_HOST_DEVICE float mfD(Vec3f h) const {
    return anisotropic() ? microfacetD(dist, alpha, alphaY, h) : microfacetD(dist, alpha, h);
  }
  PLC_HOST_DEVICE float mfG1(Vec3f w, Vec3f h) const {
    return anisotropic() ? microfacetG1(dist, alpha, alphaY, w, h) : microfacetG1(dist, alpha, w, h);
  }
  PLC_HOST_DEVICE float mfG(Vec3f wo, Vec3f wi, Vec3f h) const { return mfG1(wo, h) * mfG1(wi, h); }
  PLC_HOST_DEVICE Vec3f mfSample(Vec3f wo, float u1, float u2) const {
    return anisotropic() ? sampleVisibleNormal(dist, alpha, alphaY, wo, u1, u2) : sampleVisibleNormal(dist, alpha, wo, u1, u2);
  }
  // The pdf of wi = reflect(wo, h): G1(wo) D(h) / (4 wo.z).
  PLC_HOST_DEVICE float mfReflectionPdf(Vec3f wo, Vec3f h) const {
    return anisotropic() ? visibleNormalReflectionPdf(dist, alpha, alphaY, wo, h) : visibleNormalReflectionPdf(dist, alpha, wo, h);
  }
  // Every lobe is a delta: eval and pdf are 0 everywhere (mirror, glass).
  PLC_HOST_DEVICE bool isDelta() const {
    return type == BsdfType::Dielectric || type == BsdfType::ThinDielectric || (type == BsdfType::Conductor && smooth());
  }
  // Light crosses the surface: eval and pdf of RoughDielectric are non-zero below it too
  // (the smooth kinds' refraction is a delta, found by sampling alone).
  PLC_HOST_DEVICE bool transmits() const { return type == BsdfType::RoughDielectric; }
  // What a thin sheet of glass (ThinDielectric) lets through straight, light arriving from
  // wo's side: its transmission lobe's expected weight, kt (1 - 2F/(1 + F)) (sample() picks
  // it with that probability). Black for every other type.
  PLC_HOST_DEVICE RGB straightTransmission(Vec3f wo) const {
    if (type != BsdfType::ThinDielectric) return RGB{};
    return kt * (1.f - thinSheetReflectance(fabsf(dot(wo, frame.n)), eta));
  }
  // Whether light from wi can reach wo through this BSDF's non-delta lobes, by the geometric
  // normal ng on wo's side: from above it, or from below where the surface transmits; and on
  // the same side of the shading normal, which says whether eval reflects or refracts (as
  // sameSide() asks of a sample).
  PLC_HOST_DEVICE bool accepts(Vec3f wi, Vec3f ng) const {
    float c = dot(wi, ng);
    return c * dot(wi, frame.n) > 0.f && (c > 0.f || transmits());
  }
  // What the VPL integrators pass through by sampling: deltas and very glossy microfacets.
  PLC_HOST_DEVICE bool passThrough() const {
    if (isDelta() || type == BsdfType::RoughDielectric || anisotropic()) return true;
    // A smooth plastic's coat is a delta (deltaProb) over a base that a cut shades.
    return (type == BsdfType::Conductor || (type == BsdfType::Plastic && !smooth())) && alpha < kVeryGlossyAlpha;
  }
  // A very glossy rough plastic, split into its two lobes where the VPL integrators' camera
  // paths meet it: the coat, followed by sampling, and the base, which a cut shades as it
  // shades any diffuse surface (docs/materials.md). coatOnly() + baseOnly() is this BSDF, and
  // coatProb(wo) is the probability with which sample() picks the coat.
  PLC_HOST_DEVICE bool splitsCoat() const {
    return type == BsdfType::Plastic && !smooth() && !anisotropic() && alpha < kVeryGlossyAlpha;
  }
  PLC_HOST_DEVICE float coatProb(Vec3f wo) const { return plasticCoatProb(fresnelDielectric(dot(wo, frame.n), eta)); }
  // The coat alone: kd 0, so eval, pdf and sample are the microfacet lobe's.
  PLC_HOST_DEVICE Bsdf coatOnly() const {
    Bsdf b = *this;
    b.kd = RGB{};
    b.specWeight = 1.f;
    return b;
  }
  // The base alone: ks 0 and smooth, so the Fresnel-weighted diffuse base, cosine-sampled, and
  // not passed through.
  PLC_HOST_DEVICE Bsdf baseOnly() const {
    Bsdf b = *this;
    b.ks = RGB{};
    b.alpha = 0.f;
    b.specWeight = 0.f;
    return b;
  }
  // The probability that sample() returns a delta lobe from wo.
  PLC_HOST_DEVICE float deltaProb(Vec3f wo) const {
    if (isDelta()) return 1.f;
    if (type == BsdfType::Plastic && smooth()) return plasticCoatProb(fresnelDielectric(dot(wo, frame.n), eta));
    return 0.f;
  }
  PLC_HOST_DEVICE bool isZero() const {
    switch (type) {
      case BsdfType::Phong:
      case BsdfType::Plastic: return plc::isBlack(kd) && plc::isBlack(ks);
      case BsdfType::RoughDiffuse: return plc::isBlack(kd);
      case BsdfType::Conductor: return plc::isBlack(ks);
      default: return plc::isBlack(ks) && plc::isBlack(kt);
    }
  }
  // The Phong type's lobes (the VPL generator and the bounds treat them in closed form).
  PLC_HOST_DEVICE bool isPhong() const { return type == BsdfType::Phong; }
  PLC_HOST_DEVICE bool hasDiffuse() const { return isPhong() && !plc::isBlack(kd); }
  PLC_HOST_DEVICE bool hasGlossy() const { return isPhong() && !plc::isBlack(ks); }

  // The diffuse lobe's value (the same for every pair of directions on the hemisphere).
  PLC_HOST_DEVICE RGB diffuseValue() const { return kd * kInvPi; }

  // The Phong glossy lobe seen from wo (world, pointing away from the surface): its axis is
  // the mirror direction of wo. By reciprocity the same record serves light arriving from wo.
  PLC_HOST_DEVICE GlossyEmission glossyEmission(Vec3f wo) const {
    return GlossyEmission{reflect(wo, frame.n), ns, ks};
  }

  // Plastic's diffuse base with the coat's transmission folded in: Kd' / (pi eta^2).
  PLC_HOST_DEVICE RGB plasticBase() const {
    RGB d = kd;
    if (nonlinear)
      d = RGB{kd.r / (1.f - kd.r * fdr), kd.g / (1.f - kd.g * fdr), kd.b / (1.f - kd.b * fdr)};
    else
      d = kd / (1.f - fdr);
    return d * (kInvPi / (eta * eta));
  }

  // Rough microfacet reflection in the local frame (both z > 0): D G / (4 cos_o cos_i) and
  // the microfacet normal's cosine with wo, for the caller's Fresnel term.
  PLC_HOST_DEVICE float microfacetReflection(Vec3f lo, Vec3f li, float& cosOH) const {
    Vec3f h = normalize(lo + li);
    cosOH = dot(lo, h);
    if (!(cosOH > 0.f)) return 0.f;
    return mfD(h) * mfG(lo, li, h) / (4.f * lo.z * li.z);
  }

  // Probability that plastic samples its coat, given cos_o.
  PLC_HOST_DEVICE float plasticCoatProb(float fo) const {
    float a = fo * specWeight, b = (1.f - fo) * (1.f - specWeight);
    return a + b > 0.f ? a / (a + b) : 0.f;
  }

  // f(wo, wi) for world directions pointing away from the surface (non-delta lobes). The
  // Phong type inline (the cut's inner loop), the others out of line.
  PLC_HOST_DEVICE PLC_FORCEINLINE RGB eval(Vec3f wo, Vec3f wi) const {
    float cosO = dot(wo, frame.n), cosI = dot(wi, frame.n);
    if (cosO <= 0.f) return RGB{};
    if (cosI <= 0.f) return type == BsdfType::RoughDielectric ? evalOther(wo, wi, cosO, cosI) : RGB{};
    if (type == BsdfType::Phong) {
      RGB f = diffuseValue();
      if (!plc::isBlack(ks)) f += ks * glossyLobe(reflect(wo, frame.n), ns, wi);
      return f;
    }
    return evalOther(wo, wi, cosO, cosI);
  }

  PLC_HOST_DEVICE PLC_NOINLINE RGB evalOther(Vec3f wo, Vec3f wi, float cosO, float cosI) const {
    switch (type) {
      case BsdfType::Conductor: {
        if (smooth()) return RGB{};
        float cosOH;
        float m = microfacetReflection(frame.toLocal(wo), frame.toLocal(wi), cosOH);
        return m > 0.f ? ks * fresnelConductor(cosOH, etaC, kC) * m : RGB{};
      }
      case BsdfType::Plastic: {
        RGB f;
        if (disney >= 0.f) {
          f = kd * (kInvPi * disneyDiffuseShape(disney, frame.toLocal(wo), frame.toLocal(wi)));
        } else {
          float fo = fresnelDielectric(cosO, eta), fi = fresnelDielectric(cosI, eta);
          f = plasticBase() * ((1.f - fo) * (1.f - fi));
        }
        if (!smooth()) {
          float cosOH;
          float m = microfacetReflection(frame.toLocal(wo), frame.toLocal(wi), cosOH);
          if (m > 0.f) f += ks * (fresnelDielectric(cosOH, eta) * m);
        }
        return f;
      }
      case BsdfType::RoughDiffuse:
        return kd * (kInvPi * orenNayarShape(alpha, frame.toLocal(wo), frame.toLocal(wi)));
      case BsdfType::RoughDielectric: {
        Vec3f lo = frame.toLocal(wo), li = frame.toLocal(wi), h;
        float oh, ih, den2;
        if (!roughDielectricHalf(lo, li, h, oh, ih, den2)) return RGB{};
        float f = fresnelDielectric(oh, eta);
        float dg = mfD(h) * mfG(lo, li, h);
        if (cosI > 0.f) return ks * (f * dg / (4.f * cosO * cosI));
        return kt * ((1.f - f) * dg * (oh * -ih) / (cosO * -cosI * den2));
      }
      default: return RGB{};
    }
  }

  // Rough glass: the microfacet normal h (up) of the pair lo, li (local; lo above, li on either
  // side), wo.h and wi.h, and for refraction (wo.h + eta wi.h)^2; false where no microfacet
  // joins them (wo or wi on its back).
  PLC_HOST_DEVICE bool roughDielectricHalf(Vec3f lo, Vec3f li, Vec3f& h, float& oh, float& ih, float& den2) const {
    if (li.z == 0.f) return false;
    bool reflection = li.z > 0.f;
    h = reflection ? lo + li : lo + li * eta;
    float l2 = lengthSquared(h);
    if (!(l2 > 0.f)) return false;
    h = h * (1.f / sqrtf(l2));
    if (h.z < 0.f) h = -h;
    oh = dot(lo, h);
    ih = dot(li, h);
    if (!(oh > 0.f)) return false;
    if (reflection) {
      den2 = 0.f;
      return ih > 0.f;
    }
    float den = oh + eta * ih;
    den2 = den * den;
    return ih < 0.f && den2 > 0.f;
  }

  PLC_HOST_DEVICE float pdf(Vec3f wo, Vec3f wi) const {
    float cosO = dot(wo, frame.n), cosI = dot(wi, frame.n);
    if (cosO <= 0.f) return 0.f;
    if (cosI <= 0.f) return type == BsdfType::RoughDielectric ? pdfOther(wo, wi, cosO, cosI) : 0.f;
    if (type == BsdfType::Phong) {
      float p = diffuseProb * cosI * kInvPi;
      if (diffuseProb < 1.f) p += (1.f - diffuseProb) * phongLobePdf(dot(reflect(wo, frame.n), wi), ns);
      return p;
    }
    return pdfOther(wo, wi, cosO, cosI);
  }

  PLC_HOST_DEVICE PLC_NOINLINE float pdfOther(Vec3f wo, Vec3f wi, float cosO, float cosI) const {
    switch (type) {
      case BsdfType::Conductor: {
        if (smooth()) return 0.f;
        Vec3f lo = frame.toLocal(wo), h = normalize(lo + frame.toLocal(wi));
        return mfReflectionPdf(lo, h);
      }
      case BsdfType::Plastic: {
        float pc = plasticCoatProb(fresnelDielectric(cosO, eta));
        float p = (1.f - pc) * cosI * kInvPi;
        if (!smooth()) {
          Vec3f lo = frame.toLocal(wo), h = normalize(lo + frame.toLocal(wi));
          p += pc * mfReflectionPdf(lo, h);
        }
        return p;
      }
      case BsdfType::RoughDiffuse: return cosI * kInvPi;
      case BsdfType::RoughDielectric: {
        Vec3f lo = frame.toLocal(wo), li = frame.toLocal(wi), h;
        float oh, ih, den2;
        if (!roughDielectricHalf(lo, li, h, oh, ih, den2)) return 0.f;
        float f = fresnelDielectric(oh, eta);
        // The visible normal's density, G1(wo) (wo.h) D / cos_o, times dh/dwi.
        float ph = mfG1(lo, h) * oh * mfD(h) / lo.z;
        if (cosI > 0.f) return f * ph / (4.f * oh);
        return (1.f - f) * ph * eta * eta * -ih / den2;
      }
      default: return 0.f;
    }
  }

  // Samples wi; false when there is none (below the surface, absorbed). `mode` matters only
  // for refraction.
  PLC_HOST_DEVICE bool sample(Vec3f wo, float uLobe, float u1, float u2, BsdfSample& s,
                              Transport mode = Transport::Radiance) const {
    float cosO = dot(wo, frame.n);
    if (cosO <= 0.f) return false;
    s.delta = false;
    switch (type) {
      case BsdfType::Phong: {
        if (uLobe < diffuseProb) {
          s.wi = frame.toWorld(sampleCosineHemisphere(u1, u2));
        } else {
          Frame lobe = Frame::fromNormal(reflect(wo, frame.n));
          s.wi = lobe.toWorld(samplePhongLobe(u1, u2, ns));
        }
        return finishSample(wo, s);
      }
      case BsdfType::Conductor: {
        if (smooth()) {
          s.wi = reflect(wo, frame.n);
          s.weight = ks * fresnelConductor(cosO, etaC, kC);
          s.pdf = 0.f;
          s.delta = true;
          return true;
        }
        Vec3f lo = frame.toLocal(wo);
        Vec3f h = mfSample(lo, u1, u2);
        s.wi = frame.toWorld(reflect(lo, h));
        return finishSample(wo, s);
      }
      case BsdfType::Plastic: {
        float fo = fresnelDielectric(cosO, eta);
        float pc = plasticCoatProb(fo);
        if (uLobe < pc) {
          if (smooth()) {
            s.wi = reflect(wo, frame.n);
            s.weight = ks * (fo / pc);
            s.pdf = 0.f;
            s.delta = true;
            return true;
          }
          Vec3f lo = frame.toLocal(wo);
          s.wi = frame.toWorld(reflect(lo, mfSample(lo, u1, u2)));
        } else {
          s.wi = frame.toWorld(sampleCosineHemisphere(u1, u2));
        }
        if (smooth()) {
          // Only the base is non-delta: its own pdf, without the coat's.
          float cosI = dot(s.wi, frame.n);
          if (cosI <= 0.f) return false;
          s.pdf = (1.f - pc) * cosI * kInvPi;
          s.weight = eval(wo, s.wi) * (cosI / s.pdf);
          return s.pdf > 0.f;
        }
        return finishSample(wo, s);
      }
      case BsdfType::Dielectric: {
        float cosT;
        float f = fresnelDielectric(cosO, eta, cosT);
        s.delta = true;
        s.pdf = 0.f;
        if (uLobe < f) {
          s.wi = reflect(wo, frame.n);
          s.weight = ks;
        } else {
          s.wi = normalize(refract(wo, frame.n, eta, cosT));
          s.weight = mode == Transport::Radiance ? kt * (1.f / (eta * eta)) : kt;
        }
        return true;
      }
      case BsdfType::RoughDiffuse: {
        s.wi = frame.toWorld(sampleCosineHemisphere(u1, u2));
        return finishSample(wo, s);
      }
      case BsdfType::RoughDielectric: {
        Vec3f lo = frame.toLocal(wo);
        Vec3f h = mfSample(lo, u1, u2);
        float oh = dot(lo, h), cosT;
        if (!(oh > 0.f)) return false;
        float f = fresnelDielectric(oh, eta, cosT);
        bool reflection = uLobe < f;
        Vec3f li = reflection ? reflect(lo, h) : normalize(refract(lo, h, eta, cosT));
        if (reflection ? !(li.z > 0.f) : !(li.z < 0.f)) return false;
        s.wi = frame.toWorld(li);
        s.pdf = pdf(wo, s.wi);
        if (!(s.pdf > 0.f)) return false;
        s.weight = eval(wo, s.wi) * (fabsf(dot(s.wi, frame.n)) / s.pdf);
        if (!reflection && mode == Transport::Importance) s.weight = s.weight * (eta * eta);
        return true;
      }
      case BsdfType::ThinDielectric: {
        float r = thinSheetReflectance(cosO, eta);
        s.delta = true;
        s.pdf = 0.f;
        if (uLobe < r) {
          s.wi = reflect(wo, frame.n);
          s.weight = ks;
        } else {
          s.wi = -wo;
          s.weight = kt;
        }
        return true;
      }
    }
    return false;
  }

 private:
  PLC_HOST_DEVICE bool finishSample(Vec3f wo, BsdfSample& s) const {
    float cosI = dot(s.wi, frame.n);
    if (cosI <= 0.f) return false;
    s.pdf = pdf(wo, s.wi);
    if (!(s.pdf > 0.f)) return false;
    s.weight = eval(wo, s.wi) * (cosI / s.pdf);
    return true;
  }
};

// Whether a material has a lobe that the VPL integrators follow rather than shade (a delta,
// or a very glossy microfacet lobe).
PLC_HOST_DEVICE PLC_INLINE bool hasSpecularLobe(const BsdfParams& p) {
  if (p.anisotropic()) return true;  // passed through
  switch (p.type) {
    case BsdfType::Phong:
    case BsdfType::RoughDiffuse: return false;
    case BsdfType::Conductor: return p.alpha < kVeryGlossyAlpha;
    case BsdfType::Plastic: return p.alpha < kVeryGlossyAlpha;  // a delta coat, or very glossy
    default: return true;
  }
}

// A sampled direction leaves on the side the BSDF meant (above for reflection, below for
// refraction) by the geometric normal too: with shading normals the two can disagree, and
// such a sample would leak through the surface.
PLC_HOST_DEVICE PLC_INLINE bool sameSide(Vec3f wi, Vec3f ng, Vec3f ns) { return dot(wi, ng) * dot(wi, ns) > 0.f; }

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
