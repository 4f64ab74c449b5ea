#pragma once
// The shading point at a ray hit: position, normals, material and BSDF.
#include "accel/ray.h"
#include "lightcuts/vpl_shading.h"
#include "scene/scene.h"

namespace plc {

struct SurfacePoint {
  Vec3f p;
  Vec3f ng;        // geometric normal, the triangle's front side
  Vec3f ns;        // shading normal on the same side as ng
  bool smooth;     // ns is interpolated from vertex normals (else ns == ng)
  bool frontFace;  // the ray arrived at the front side
  const Material* material;
  uint32_t prim;
};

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
  sp.prim = hit.prim;
  return sp;
}

inline RGB diffuseAlbedo(const Scene& scene, const SurfacePoint& sp, const Hit& hit) {
  const Material& m = *sp.material;
  if (m.kdTexture < 0) return m.kd;
  const Vec2f* uv = &scene.cornerUVs[3 * sp.prim];
  float b0 = 1.f - hit.b1 - hit.b2;
  float u = uv[0].x * b0 + uv[1].x * hit.b1 + uv[2].x * hit.b2;
  float v = uv[0].y * b0 + uv[1].y * hit.b1 + uv[2].y * hit.b2;
  return m.kd * scene.textures[m.kdTexture].lookup(u, v);
}

// BSDF at the hit, with normals flipped toward wo (two-sided reflection, unless the material
// is one-sided: then black from behind, except glass, which has two sides by nature).
inline Bsdf surfaceBsdf(const Scene& scene, const SurfacePoint& sp, const Hit& hit, Vec3f wo) {
  bool front = dot(wo, sp.ng) >= 0.f;
  Vec3f ns = front ? sp.ns : -sp.ns;
  const Material& m = *sp.material;
  if (!front && !m.twoSided && m.type != BsdfType::Dielectric && m.type != BsdfType::ThinDielectric)
    return Bsdf::make(ns, RGB{}, RGB{}, 1.f);
  if (m.type == BsdfType::Phong) return Bsdf::make(ns, diffuseAlbedo(scene, sp, hit), m.ks, m.ns);
  bool diffuse = m.type == BsdfType::Plastic || m.type == BsdfType::RoughDiffuse;
  return Bsdf::make(ns, m, diffuse ? diffuseAlbedo(scene, sp, hit) : RGB{}, front);
}

// The side of ng that wo lies on.
inline Vec3f facingNormal(Vec3f ng, Vec3f wo) { return dot(wo, ng) >= 0.f ? ng : -ng; }

// Where a lightcut is evaluated for the camera ray that made the hit.
inline ShadingPoint shadingPoint(const Scene& scene, const SurfacePoint& sp, const Hit& hit, const Ray& ray) {
  Vec3f wo = -ray.d;
  return ShadingPoint{sp.p, facingNormal(sp.ng, wo), wo, surfaceBsdf(scene, sp, hit, wo)};
}

}  // namespace plc
