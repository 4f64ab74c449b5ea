#pragma once
// Virtual point lights: the point lights Lightcuts clusters. Four kinds, each in its own
// tree because their bounds differ (Walter 2005 sec. 4):
//   omni        point lights, intensity I (W/sr) in every direction
//   oriented    cosine emitters: I(w) = I0 max(0, cos(n, w)); points sampled on area lights
//               and the diffuse part of the indirect VPLs left along light paths
//   directional a direction of travel d and irradiance E: the directional light, and
//               directions sampled from the environment
//   glossy      the glossy part of an indirect VPL: I(w) = power lobe(w) cos(n, w), the lobe
//               of the surface's BSDF seen from the direction the light arrived from: the
//               Phong lobe glossyLobe(axis, e, w) (material/bsdf.h), or any other non-delta
//               lobe (microfacet, plastic's base) scaled to at most 1 (vpl/emission.h)
#include <cstdint>

#include "core/rgb.h"

namespace plc {

enum class LightKind : int { Omni = 0, Oriented = 1, Directional = 2, Glossy = 3 };
constexpr int kLightKinds = 4;

// The octahedral code (core/cone.h) that marks "the shading normal is n" (flat surfaces):
// encodeOctahedral never writes -32768 in either half.
constexpr uint32_t kFlatShadingNormal = 0x80008000u;

// One VPL: a flat POD (40 bytes) that CPU and GPU kernels read as it is.
struct Vpl {
  Vec3f p;    // position (unused for directional)
  Vec3f n;    // oriented: the geometric emitting normal; directional: the direction light travels
  RGB power;  // omni: intensity; oriented: I0 along n; directional: irradiance
  // Oriented VPLs on surfaces with interpolated normals: the shading normal, octahedral;
  // light leaves only where it is above both (the BSDF's hemisphere). kFlatShadingNormal
  // otherwise.
  uint32_t shadingNormal = kFlatShadingNormal;
};

// What a glossy VPL's lobe is (GlossyVpl::lobe: the kind in the low 2 bits, the material
// index above them for the kinds that read the material's parameters).
enum class EmissionLobe : uint32_t { Phong = 0, PlasticBase = 1, Microfacet = 2, OrenNayar = 3 };
PLC_HOST_DEVICE PLC_INLINE uint32_t packLobe(EmissionLobe kind, uint32_t material) {
  return (material << 2) | uint32_t(kind);
}
PLC_HOST_DEVICE PLC_INLINE EmissionLobe lobeKind(uint32_t lobe) { return EmissionLobe(lobe & 3u); }
PLC_HOST_DEVICE PLC_INLINE uint32_t lobeMaterial(uint32_t lobe) { return lobe >> 2; }

// Spot lights (Mitsuba's `spot`): full intensity within the beam width, falling linearly in
// angle to 0 at the cutoff angle. Their omni VPL keeps the axis in n (zero: a point light)
// and both angles in shadingNormal, 16 bits each (packSpot; the scene stores the angles
// already rounded to that grid, so every integrator sees the same light).
constexpr float kSpotAngleScale = 65535.f / 3.14159265358979323846f;
PLC_HOST_DEVICE PLC_INLINE float quantizeSpotAngle(float radians) {
  return float(uint32_t(clampf(radians, 0.f, 3.14159265f) * kSpotAngleScale + 0.5f)) / kSpotAngleScale;
}
PLC_HOST_DEVICE PLC_INLINE uint32_t packSpot(float cutoff, float beam) {
  return uint32_t(cutoff * kSpotAngleScale + 0.5f) | (uint32_t(beam * kSpotAngleScale + 0.5f) << 16);
}
PLC_HOST_DEVICE PLC_INLINE float spotCutoff(uint32_t packed) { return float(packed & 0xffffu) / kSpotAngleScale; }
PLC_HOST_DEVICE PLC_INLINE float spotBeam(uint32_t packed) { return float(packed >> 16) / kSpotAngleScale; }

// The spot's falloff toward w (unit, pointing away from the light) about its unit axis.
PLC_HOST_DEVICE PLC_INLINE float spotFalloff(Vec3f axis, float cutoff, float beam, Vec3f w) {
  float c = dot(axis, w);
  if (c <= cosf(cutoff)) return 0.f;
  if (c >= cosf(beam) || !(cutoff > beam)) return 1.f;
  float angle = acosf(minf(c, 1.f));
  return clampf((cutoff - angle) / (cutoff - beam), 0.f, 1.f);
}

// An omni VPL's factor toward w: 1 for a point light, the falloff for a spot.
PLC_HOST_DEVICE PLC_FORCEINLINE float omniFalloff(const Vpl& v, Vec3f w) {
  if (v.n.x == 0.f && v.n.y == 0.f && v.n.z == 0.f) return 1.f;
  return spotFalloff(v.n, spotCutoff(v.shadingNormal), spotBeam(v.shadingNormal), w);
}

// The glossy part of a VPL (60 bytes): p, n, shadingNormal as for oriented VPLs; power
// includes the lobe's weight (flux times Ks, or the lobe's peak) and the adjoint factor for
// shading normals.
struct GlossyVpl {
  Vec3f p;
  Vec3f n;  // geometric normal on the side the light leaves
  RGB power;
  uint32_t shadingNormal = kFlatShadingNormal;
  Vec3f axis;      // Phong: the lobe axis, the mirror direction of the arrival direction;
                   // other lobes: the arrival direction itself (toward where light came from)
  float exponent;  // Phong: the lobe exponent (Ns); other lobes 0 (the tree's bound: lobe <= 1)
  uint32_t lobe = 0;  // packLobe(kind, material)
};

// The intensity that clusters sum and representatives are drawn by: the largest channel of
// the power at the lobe's peak, so that every channel of a cluster's power is at most the sum.
PLC_HOST_DEVICE PLC_FORCEINLINE float lightIntensity(const Vpl& v) { return maxComponent(v.power); }
PLC_HOST_DEVICE PLC_FORCEINLINE float lightIntensity(const GlossyVpl& v) {
  return lobeKind(v.lobe) == EmissionLobe::Phong ? maxComponent(v.power) * (v.exponent + 2.f) * kInv2Pi
                                                : maxComponent(v.power);
}

// The direction that orients a light in the tree: the normal (oriented), the direction of
// travel (directional), the lobe axis (Phong glossy) or the normal (other glossy lobes, whose
// bound is the cosine about it).
PLC_HOST_DEVICE PLC_INLINE Vec3f lightOrientation(const Vpl& v) { return v.n; }
PLC_HOST_DEVICE PLC_INLINE Vec3f lightOrientation(const GlossyVpl& v) {
  return lobeKind(v.lobe) == EmissionLobe::Phong ? v.axis : v.n;
}

// Lobe classes that the glossy tree keeps apart below its top nodes (light_tree_build.cpp):
// 0 Phong, 1 microfacet, 2 the wide lobes (plastic's base, Oren-Nayar). A cluster that mixes
// a surface's wide and sharp lobes is represented, by intensity, mostly by the sharp lobes,
// whose intensity is their peak: its estimate is then usually far too low and rarely a
// spike of the whole cluster.
constexpr int kGlossyLobeClasses = 3;
PLC_HOST_DEVICE PLC_INLINE int glossyLobeClass(const GlossyVpl& v) {
  EmissionLobe k = lobeKind(v.lobe);
  return k == EmissionLobe::Phong ? 0 : k == EmissionLobe::Microfacet ? 1 : 2;
}

}  // namespace plc
