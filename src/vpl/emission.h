#pragma once
// How a glossy VPL emits (kernel code). A VPL left where light arrived from wIn emits
// flux f(wIn, w) |w.ng| adjoint toward w. For the Phong type, f's glossy lobe is
// glossyLobe(axis, exponent, w) with the weight Ks in the VPL's power. Every other non-delta
// lobe is written as power * lobe(w) * |w.ng|, with lobe(w) <= 1 in every channel, so that the
// light tree's bound for it is the power alone (exponent 0):
//   plastic's base   f = B (1 - F(cos_in)) (1 - F(cos_w)), B = Kd' / (pi eta^2):
//                    power = flux adjoint B (1 - F(cos_in)), lobe = 1 - F(cos_w);
//                    Disney's base f = Kd/pi S(wIn, w), S <= disneyDiffusePeak(cos_in) = P:
//                    power = flux adjoint Kd/pi P, lobe = S / P;
//   Oren-Nayar       f = Kd/pi S(wIn, w), S <= A + B tan(theta_in) = P:
//                    power = flux adjoint Kd/pi P, lobe = S / P;
//   microfacet       f = Ks F(wIn.h) D(h) G1(wIn) G1(w) / (4 cos_in cos_w), with D <= Dmax
//                    (1 / (pi alpha^2) for alpha <= 1/sqrt 2) and G1(w)/cos_w <= M (microfacet.h):
//                    power = flux adjoint Ks G1(wIn) Dmax M / (4 cos_in),
//                    lobe = F(wIn.h) (D / Dmax) (G1(w) / cos_w) / M.
// Cosines are about the shading normal the VPL keeps (the BSDF's frame).
#include "core/cone.h"
#include "material/bsdf.h"
#include "vpl/vpl.h"

namespace plc {

PLC_HOST_DEVICE PLC_INLINE float microfacetPeak(Microfacet type, float alpha) {
  return maskingOverCosineBound(type, alpha) * microfacetDBound(type, alpha, 1.f);
}

// The power factor of a non-Phong lobe for light arriving from wIn (times flux and adjoint).
PLC_HOST_DEVICE PLC_INLINE RGB plasticBaseEmissionScale(const Bsdf& b, Vec3f wIn) {
  float ci = dot(wIn, b.frame.n);
  if (!(ci > 0.f)) return RGB{};
  if (b.disney >= 0.f) return b.kd * (kInvPi * disneyDiffusePeak(b.disney, ci));
  return b.plasticBase() * (1.f - fresnelDielectric(ci, b.eta));
}
PLC_HOST_DEVICE PLC_INLINE RGB microfacetEmissionScale(const Bsdf& b, Vec3f wIn) {
  float ci = dot(wIn, b.frame.n);
  if (!(ci > 0.f)) return RGB{};
  Vec3f li = b.frame.toLocal(wIn);
  float g1 = 1.f / (1.f + microfacetLambda(b.dist, b.alpha, li));
  return b.ks * (g1 * microfacetPeak(b.dist, b.alpha) / (4.f * ci));
}

PLC_HOST_DEVICE PLC_INLINE RGB orenNayarEmissionScale(const Bsdf& b, Vec3f wIn) {
  float ci = dot(wIn, b.frame.n);
  if (!(ci > 0.f)) return RGB{};
  return b.kd * (kInvPi * orenNayarPeak(b.alpha, ci));
}

// The shading normal a VPL keeps (its geometric normal on flat surfaces).
PLC_HOST_DEVICE PLC_INLINE Vec3f vplShadingNormal(uint32_t shadingNormal, Vec3f n) {
  return shadingNormal == kFlatShadingNormal ? n : decodeOctahedral(shadingNormal);
}

// lobe(w) of a glossy VPL toward w (pointing away from it); params: the scene's materials.
PLC_HOST_DEVICE PLC_INLINE RGB glossyVplLobe(const GlossyVpl& v, const BsdfParams* params, Vec3f w) {
  EmissionLobe kind = lobeKind(v.lobe);
  if (kind == EmissionLobe::Phong) return rgb(glossyLobe(v.axis, v.exponent, w));
  const BsdfParams& p = params[lobeMaterial(v.lobe)];
  Vec3f ns = vplShadingNormal(v.shadingNormal, v.n);
  float cw = dot(w, ns);
  if (!(cw > 0.f)) return RGB{};
  if (kind == EmissionLobe::PlasticBase && !(p.disneyRoughness >= 0.f)) return rgb(1.f - fresnelDielectric(cw, p.eta));
  Frame f = Frame::fromNormal(ns);
  Vec3f li = f.toLocal(v.axis), lw = f.toLocal(w);
  if (!(li.z > 0.f)) return RGB{};
  if (kind == EmissionLobe::PlasticBase)
    return rgb(disneyDiffuseShape(p.disneyRoughness, li, lw) / disneyDiffusePeak(p.disneyRoughness, li.z));
  if (kind == EmissionLobe::OrenNayar) return rgb(orenNayarShape(p.alpha, li, lw) / orenNayarPeak(p.alpha, li.z));
  Vec3f h = normalize(li + lw);
  float cosH = dot(li, h);
  if (!(cosH > 0.f)) return RGB{};
  float value = microfacetD(p.distribution, p.alpha, h) * microfacetG1(p.distribution, p.alpha, lw, h) /
                (lw.z * microfacetPeak(p.distribution, p.alpha));
  RGB fr = p.type == BsdfType::Conductor ? fresnelConductor(cosH, p.etaC, p.kC) : rgb(fresnelDielectric(cosH, p.eta));
  return fr * value;
}

}  // namespace plc
