#pragma once
// The shading point at a ray hit: position, normals, material and BSDF.
#include <cstring>

#include "accel/ray.h"
#include "core/rng.h"
#include "lightcuts/vpl_shading.h"
#include "scene/scene.h"

namespace plc {

struct SurfacePoint {
  Vec3f p;
  Vec3f ng;        // geometric normal, the triangle's front side
  Vec3f ns;        // shading normal on the same side as ng
  bool smooth;     // ns is interpolated from vertex normals (else ns == ng)
  bool frontFace;  // the ray arrived at the front side
  const Material* material;  // a mixture's drawn component (Material::mixA, mixB)
  uint32_t prim;
  float b1, b2;  // barycentrics of the hit
  // A uniform number in [0, 1) for choices made at the point: a fractional glTF metallic's
  // (metallicRoughnessAt). 0 where the material makes none.
  float choice = 0.f;
  // Emitted radiance toward the ray (front face only, else black).
  RGB emitted(const Scene& scene) const { return frontFace ? scene.emission(prim, b1, b2) : RGB{}; }
};

// The triangle's tangents dp/du and dp/dv from its texture coordinates; false where it has
// no (u, v) parametrization.
inline bool uvTangents(const Scene& scene, size_t t, Vec3f& dpdu, Vec3f& dpdv) {
  const Vec2f* uv = &scene.cornerUVs[3 * t];
  Vec3f p0 = scene.vertex(t, 0), p1 = scene.vertex(t, 1), p2 = scene.vertex(t, 2);
  float du02 = uv[0].x - uv[2].x, dv02 = uv[0].y - uv[2].y, du12 = uv[1].x - uv[2].x, dv12 = uv[1].y - uv[2].y;
  float det = du02 * dv12 - dv02 * du12;
  if (!(fabsf(det) > 1e-12f)) return false;
  Vec3f dp02 = p0 - p2, dp12 = p1 - p2;
  dpdu = (dp02 * dv12 - dp12 * dv02) * (1.f / det);
  dpdv = (dp12 * du02 - dp02 * du12) * (1.f / det);
  return true;
}

// Takes nb as the shading normal if it is finite and in front of the surface.
inline void setShadingNormal(SurfacePoint& sp, Vec3f nb) {
  if (!isFinite(nb) || !(dot(nb, sp.ng) > 1e-4f)) return;
  sp.ns = nb;
  sp.smooth = true;
}

// A bump map (Mitsuba's bumpmap): the surface displaced along its shading normal n by the
// height h(u, v) gets the tangents dp/du + n (dh/du - n.dp/du) and the same in v, and the
// shading normal their cross product, on n's side. The height's derivatives are central
// differences of the bilinear texture half a texel apart. Unchanged where the triangle has
// no (u, v) parametrization or the bumped normal would fall behind the surface.
inline void applyBump(const Scene& scene, const Hit& hit, SurfacePoint& sp) {
  const Material& m = *sp.material;
  const Texture& tex = scene.textures[size_t(m.bumpTexture)];
  Vec3f dpdu, dpdv;
  if (!uvTangents(scene, hit.prim, dpdu, dpdv)) return;
  Vec2f st = scene.uvAt(hit.prim, hit.b1, hit.b2);
  float eu = 0.5f / float(tex.width), ev = 0.5f / float(tex.height);
  auto h = [&](float u, float v) { return m.bumpScale * luminance(tex.lookup(u, v)); };
  float dhdu = (h(st.x + eu, st.y) - h(st.x - eu, st.y)) / (2.f * eu);
  float dhdv = (h(st.x, st.y + ev) - h(st.x, st.y - ev)) / (2.f * ev);
  Vec3f n = sp.ns;
  Vec3f a = dpdu + n * (dhdu - dot(n, dpdu)), b = dpdv + n * (dhdv - dot(n, dpdv));
  Vec3f nb = normalize(cross(a, b));
  if (dot(nb, n) < 0.f) nb = -nb;
  setShadingNormal(sp, nb);
}

// A normal map: the texel's tangent-space normal (2t - 1; +x along dp/du, +y along dp/dv, both
// made orthogonal to the interpolated normal n, +z along n) becomes the shading normal. dp/dv
// is flipped where the parametrization is mirrored, so +y stays on the side of dp/dv. glTF's
// tangent convention when a mesh gives no tangents; unchanged where there are no (u, v).
inline void applyNormalMap(const Scene& scene, const Hit& hit, SurfacePoint& sp) {
  const Material& m = *sp.material;
  Vec3f dpdu, dpdv;
  if (!uvTangents(scene, hit.prim, dpdu, dpdv)) return;
  Vec3f n = sp.ns;
  Vec3f t = normalize(dpdu - n * dot(n, dpdu));
  Vec3f b = cross(n, t);
  if (dot(b, dpdv) < 0.f) b = -b;
  Vec2f st = scene.uvAt(hit.prim, hit.b1, hit.b2);
  RGB c = scene.textures[size_t(m.normalTexture)].lookup(st.x, st.y);
  float x = (2.f * c.r - 1.f) * m.normalScale, y = (2.f * c.g - 1.f) * m.normalScale, z = 2.f * c.b - 1.f;
  setShadingNormal(sp, normalize(t * x + b * y + n * z));
}

// The hash behind a point's choices (SurfacePoint::choice, a mixture's component): of the
// ray and its hit, so the same ray finds the same choice wherever its surface point is
// rebuilt, and every other ray, being random, an independent one. The expectation over the
// rays is then the mixture, as with any stochastic choice of a lobe.
inline uint64_t surfaceHash(const Ray& ray, const Hit& hit) {
  auto bits = [](float f) {
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return uint64_t(u);
  };
  uint64_t h = hashCombine(bits(ray.o.x) | bits(ray.o.y) << 32, bits(ray.o.z) | bits(ray.d.x) << 32);
  h = hashCombine(h, bits(ray.d.y) | bits(ray.d.z) << 32);
  return hashCombine(h, (bits(hit.b1) | bits(hit.b2) << 32) ^ (uint64_t(hit.prim) * 0x9e3779b97f4a7c15ull));
}

// The uniform number in [0, 1) of a hash's top 24 bits, and the hash moved on.
inline float nextChoice(uint64_t& h) {
  float u = float(h >> 40) * 0x1p-24f;
  h = mix64(h);
  return u;
}

// A mixture's weight at the hit: the probability of its second component.
inline float mixWeightAt(const Scene& scene, const Material& m, const Hit& hit) {
  if (m.mixWeightTexture < 0) return m.mixWeight;
  Vec2f uv = scene.uvAt(hit.prim, hit.b1, hit.b2);
  return m.mixWeight * average(scene.textures[size_t(m.mixWeightTexture)].lookup(uv.x, uv.y));
}

inline SurfacePoint surfacePoint(const Scene& scene, const Ray& ray, const Hit& hit) {
  SurfacePoint sp;
  size_t t = hit.prim;
  Vec3f v0 = scene.vertex(t, 0), v1 = scene.vertex(t, 1), v2 = scene.vertex(t, 2);
  float b0 = 1.f - hit.b1 - hit.b2;
  sp.p = scene.pointAt(t, hit.b1, hit.b2);
  sp.ng = normalize(cross(v1 - v0, v2 - v0));
  sp.ns = sp.ng;
  sp.smooth = false;
  const Vec3f* cn = &scene.cornerNormals[3 * t];
  if (lengthSquared(cn[0]) > 0.f && lengthSquared(cn[1]) > 0.f && lengthSquared(cn[2]) > 0.f) {
    Vec3f n = normalize(cn[0] * b0 + cn[1] * hit.b1 + cn[2] * hit.b2);
    if (isFinite(n) && lengthSquared(n) > 0.f) {
      sp.ns = dot(n, sp.ng) < 0.f ? -n : n;
      sp.smooth = true;
    }
  }
  sp.frontFace = dot(ray.d, sp.ng) < 0.f;
  sp.material = &scene.materials[scene.triMaterial[t]];
  if (sp.material->mixed() || sp.material->metallicRoughness) {
    // A mixture draws its component (mixtures nest, at most kMaxMixDepth deep: the loaders
    // keep them so, and acyclic).
    uint64_t h = surfaceHash(ray, hit);
    for (int depth = 0; sp.material->mixed() && depth < Material::kMaxMixDepth; ++depth) {
      const Material& m = *sp.material;
      sp.material = &scene.materials[size_t(nextChoice(h) < mixWeightAt(scene, m, hit) ? m.mixB : m.mixA)];
    }
    sp.choice = nextChoice(h);
  }
  sp.prim = hit.prim;
  sp.b1 = hit.b1;
  sp.b2 = hit.b2;
  if (sp.material->normalTexture >= 0) applyNormalMap(scene, hit, sp);
  if (sp.material->bumpTexture >= 0) applyBump(scene, hit, sp);
  return sp;
}

inline RGB diffuseAlbedo(const Scene& scene, const SurfacePoint& sp, const Hit& hit) {
  const Material& m = *sp.material;
  // Vertex colours (glTF's COLOR_0) multiply it, where the scene has them.
  RGB kd = scene.cornerColors.empty() ? m.kd : m.kd * scene.colorAt(sp.prim, hit.b1, hit.b2);
  if (m.kdTexture < 0) return kd;
  Vec2f uv = scene.uvAt(sp.prim, hit.b1, hit.b2);
  return kd * scene.textures[m.kdTexture].lookup(uv.x, uv.y);
}

// The specular reflectance at the point: ks times its texture's.
inline RGB specularAt(const Scene& scene, const SurfacePoint& sp, const Hit& hit) {
  const Material& m = *sp.material;
  if (m.ksTexture < 0) return m.ks;
  Vec2f uv = scene.uvAt(sp.prim, hit.b1, hit.b2);
  return m.ks * scene.textures[size_t(m.ksTexture)].lookup(uv.x, uv.y);
}

// glTF's metallic-roughness textures at the point (Material::metallicRoughness): the BSDF
// parameters there, and the diffuse albedo of a non-metal.
inline BsdfParams metallicRoughnessAt(const Scene& scene, const SurfacePoint& sp, const Hit& hit, RGB& kd) {
  const Material& m = *sp.material;
  BsdfParams p = m;
  if (m.ksTexture >= 0) p.ks = specularAt(scene, sp, hit);  // Mitsuba's textured specular reflectance
  Vec2f uv = scene.uvAt(sp.prim, hit.b1, hit.b2);
  RGB base = rgbMin(diffuseAlbedo(scene, sp, hit), 1.f);
  // glTF packs both in one image: look it up once.
  auto texel = [&](int t) { return t >= 0 ? scene.textures[size_t(t)].lookup(uv.x, uv.y) : rgb(1.f); };
  RGB mt = texel(m.metallicTexture);
  RGB rt = m.roughnessTexture == m.metallicTexture ? mt : texel(m.roughnessTexture);
  float metallic = m.metallic * mt.b, rough = m.roughness * rt.g;
  p.alpha = alphaFromRoughness(rough);
  p.alphaV = 0.f;  // glTF's roughness is isotropic
  if (m.disneyRoughness >= 0.f) p.disneyRoughness = rough;  // Mitsuba's principled base
  kd = base;
  if (metallic > sp.choice) {  // a conductor with probability metallic
    p.type = BsdfType::Conductor;
    p.etaC = etaForReflectance(base);
    p.kC = RGB{};
    p.ks = rgb(1.f);
    kd = RGB{};
  }
  return p;
}

// BSDF at the hit, with normals flipped toward wo (two-sided reflection, unless the material
// is one-sided: then black from behind, except glass, which has two sides by nature).
inline Bsdf surfaceBsdf(const Scene& scene, const SurfacePoint& sp, const Hit& hit, Vec3f wo) {
  bool front = dot(wo, sp.ng) >= 0.f;
  Vec3f ns = front ? sp.ns : -sp.ns;
  const Material& m = *sp.material;
  if (!front && !m.twoSided && !m.glass()) return Bsdf::make(ns, RGB{}, RGB{}, 1.f);
  if (m.metallicRoughness) {
    RGB kd;
    BsdfParams p = metallicRoughnessAt(scene, sp, hit, kd);
    return Bsdf::make(ns, p, kd, front);
  }
  if (m.type == BsdfType::Phong) return Bsdf::make(ns, diffuseAlbedo(scene, sp, hit), specularAt(scene, sp, hit), m.ns);
  bool diffuse = m.type == BsdfType::Plastic || m.type == BsdfType::RoughDiffuse;
  Vec3f dpdu, dpdv;
  // An anisotropic roughness follows dp/du (Mitsuba's frame), where there are (u, v).
  bool tangent = m.anisotropic() && uvTangents(scene, sp.prim, dpdu, dpdv);
  if (m.ksTexture >= 0) {
    BsdfParams p = m;
    p.ks = specularAt(scene, sp, hit);
    return Bsdf::make(ns, p, diffuse ? diffuseAlbedo(scene, sp, hit) : RGB{}, front, tangent ? &dpdu : nullptr);
  }
  return Bsdf::make(ns, m, diffuse ? diffuseAlbedo(scene, sp, hit) : RGB{}, front, tangent ? &dpdu : nullptr);
}

// The side of ng that wo lies on.
inline Vec3f facingNormal(Vec3f ng, Vec3f wo) { return dot(wo, ng) >= 0.f ? ng : -ng; }

// Where a lightcut is evaluated for the camera ray that made the hit.
inline ShadingPoint shadingPoint(const Scene& scene, const SurfacePoint& sp, const Hit& hit, const Ray& ray) {
  Vec3f wo = -ray.d;
  return ShadingPoint{sp.p, facingNormal(sp.ng, wo), wo, surfaceBsdf(scene, sp, hit, wo)};
}

}  // namespace plc
