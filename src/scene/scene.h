#pragma once
// The committed scene: flat triangle arrays, materials, lights and camera. Built by the
// loader (scene_loader.h) or by code, then finalize() derives emitters and light sampling.
#include <algorithm>
#include <string>
#include <vector>

#include "core/bbox.h"
#include "core/rng.h"
#include "core/rgb.h"
#include "core/sampling.h"
#include "scene/camera.h"
#include "scene/environment.h"
#include "scene/material.h"
#include "vpl/vpl.h"

namespace plc {

struct PointLight {
  Vec3f position;
  RGB intensity;  // W/sr (a spot's, on its axis)
  // A spot light: the unit axis (zero for a point light), the cutoff angle and the beam
  // width in radians (on packSpot's grid, vpl/vpl.h); the falloff is spotFalloff.
  Vec3f spotAxis{};
  float cutoff = 0.f, beam = 0.f;
  bool isSpot() const { return spotAxis.x != 0.f || spotAxis.y != 0.f || spotAxis.z != 0.f; }
  // A spot along axis (any length but 0), its angles in radians put on packSpot's grid.
  static PointLight spot(Vec3f position, RGB intensity, Vec3f axis, float cutoff, float beam) {
    PointLight pl{position, intensity};
    pl.spotAxis = normalize(axis);
    pl.cutoff = quantizeSpotAngle(cutoff);
    pl.beam = quantizeSpotAngle(beam);
    return pl;
  }
  float falloff(Vec3f w) const { return isSpot() ? spotFalloff(spotAxis, cutoff, beam, w) : 1.f; }
};

struct DirectionalLight {
  Vec3f direction;  // the direction light travels (unit)
  RGB irradiance;   // W/m^2 on a surface facing the light
  // A sun of finite size: the cosine of its angular radius (1: a single direction). Its
  // light comes uniformly from the cone of directions within that radius, radiance
  // E / (pi sin^2 radius), so shadows are soft. Light samples reach it, and so does a ray
  // that leaves the scene within the disk where no light sample was taken: a camera ray, or
  // one that left a delta bounce (a mirror or glass: the sun's caustics). Scene::sunRadiance.
  float cosRadius = 1.f;
  bool hasCone() const { return cosRadius < 1.f; }
  // The disk's radiance toward -d for a ray travelling along d (0 outside it, and always 0
  // for a point-like sun, which no ray can hit).
  RGB radianceAlong(Vec3f d) const {
    if (!hasCone() || !(-dot(d, direction) >= cosRadius)) return RGB{};
    return irradiance * (1.f / (3.14159265358979f * (1.f - cosRadius * cosRadius)));
  }
  // One direction of travel from the cone (uniform, from u1, u2) and the irradiance that
  // sample stands for on a surface facing it: L times the cone's solid angle, so that the
  // average over the cone is exactly the light's irradiance on any surface it fully lights.
  Vec3f sampleDirection(float u1, float u2, RGB& e) const {
    if (!hasCone()) {
      e = irradiance;
      return direction;
    }
    float sin2 = 1.f - cosRadius * cosRadius;
    e = irradiance * (2.f * (1.f - cosRadius) / sin2);  // L 2 pi (1 - cos) with L = E / (pi sin^2)
    return Frame::fromNormal(direction).toWorld(sampleUniformCone(u1, u2, cosRadius));
  }
  // The same, drawing its two numbers from rng only for a sun with a disk (a point-like one
  // leaves the stream as it is).
  Vec3f sampleDirection(Pcg32& rng, RGB& e) const {
    if (!hasCone()) return sampleDirection(0.f, 0.f, e);
    float u1 = rng.next(), u2 = rng.next();
    return sampleDirection(u1, u2, e);
  }
};

// An opening through which the infinitely distant lights (directional and environment)
// reach the scene's interior, a window in the sense of Cycles' and pbrt-v4's portals.
// A parallelogram: corner + u e1 + v e2 for u, v in [0, 1]; n = normalize(cross(e1, e2))
// points into the interior. With portals, light paths from infinite lights start on them and
// the environment's direct light becomes a cosine emitter of the sky's radiance across them
// (exact when nothing outside stands in front of a portal).
struct Portal {
  Vec3f corner, e1, e2;
  Vec3f n;
  float area = 0.f;
  Vec3f pointAt(float u, float v) const { return corner + e1 * u + e2 * v; }
  // The area it offers light travelling along d into the interior: area * cos, lit side only.
  float crossSection(Vec3f d) const { return area * std::max(0.f, dot(d, n)); }
  // Where the ray o + t d leaves the interior through the portal, 0 < t < tmax; false if it
  // does not (it runs along or into the interior, or misses the parallelogram).
  bool exitAt(Vec3f o, Vec3f d, float tmax, float& t) const {
    float dn = dot(d, n);
    return dn < 0.f && crossesAt(o, d, dn, tmax, t);
  }
  // Where it enters the interior through the portal (the other way round).
  bool entersAt(Vec3f o, Vec3f d, float tmax, float& t) const {
    float dn = dot(d, n);
    return dn > 0.f && crossesAt(o, d, dn, tmax, t);
  }

 private:
  // The ray meets the parallelogram at 0 < t < tmax; dn = dot(d, n), not 0.
  bool crossesAt(Vec3f o, Vec3f d, float dn, float tmax, float& t) const {
    float th = dot(corner - o, n) / dn;
    if (!(th > 0.f) || th >= tmax) return false;
    Vec3f q = o + d * th - corner;
    float e11 = dot(e1, e1), e22 = dot(e2, e2), e12 = dot(e1, e2);
    float q1 = dot(q, e1), q2 = dot(q, e2), det = e11 * e22 - e12 * e12;
    float u = (q1 * e22 - q2 * e12) / det, v = (q2 * e11 - q1 * e12) / det;
    if (u < 0.f || u > 1.f || v < 0.f || v > 1.f) return false;
    t = th;
    return true;
  }
};

struct Texture {
  int width = 0, height = 0;
  std::vector<RGB> texels;  // linear RGB, row 0 at the top of the image
  float uScale = 1.f, vScale = 1.f;  // (u, v) are scaled before the lookup (Mitsuba's uvscale)
  // Then an affine map, (u, v) -> (m0 u + m1 v + m2, m3 u + m4 v + m5) (Mitsuba's offsets,
  // glTF's KHR_texture_transform), in plc's (u, v).
  float uv[6] = {1.f, 0.f, 0.f, 0.f, 1.f, 0.f};
  bool nearest = false;              // the nearest texel instead of bilinear (Mitsuba's filterType)
  // Beyond [0, 1): repeat (the default), mirror every other repeat (glTF's MIRRORED_REPEAT),
  // clamp to the edge texels (CLAMP_TO_EDGE), or black or white (Mitsuba 0.6's zero and one).
  enum class Wrap : uint8_t { Repeat, Mirror, Clamp, Zero, One };
  Wrap wrapU = Wrap::Repeat, wrapV = Wrap::Repeat;
  RGB lookup(float u, float v) const;  // bilinear, v = 0 at the bottom (OBJ)
  RGB mean() const;                    // the texels' mean (white without texels, as lookup)
};

// One entry of the light-sampling distribution used by next-event estimation.
struct LightRef {
  enum Kind : int { Area, Point, Directional, Environment } kind;
  int index;  // triangle index, point/directional light index, or 0
};

struct Scene {
  // Geometry: vertex k of triangle t is positions[indices[3t+k]].
  std::vector<Vec3f> positions;
  std::vector<uint32_t> indices;
  std::vector<int> triMaterial;
  // Per-corner attributes, 3 per triangle.
  std::vector<Vec3f> cornerNormals;  // zero vector = use the geometric normal (flat)
  std::vector<Vec2f> cornerUVs;
  // glTF's vertex colours (COLOR_0), which multiply the base colour: empty, or 3 per triangle
  // (white where a mesh has none; finalize() pads the end).
  std::vector<RGB> cornerColors;

  std::vector<Material> materials;
  std::vector<std::string> materialNames;
  std::vector<Texture> textures;

  std::vector<PointLight> pointLights;
  std::vector<DirectionalLight> directionalLights;
  bool hasEnvironment = false;
  EnvironmentLight environment;
  std::vector<Portal> portals;  // empty: infinite lights reach the whole scene

  Camera camera;
  std::string sourcePath;  // scene file, for messages

  // Derived by finalize().
  Bounds3f bounds;
  std::vector<int> emitters;          // emissive triangle indices (front face emits Ke)
  std::vector<LightRef> lights;       // all lights for next-event estimation
  std::vector<float> lightCdf;        // lights.size()+1 entries, by estimated power
  std::vector<float> lightPmf;        // per light
  std::vector<int> triLightIndex;     // triangle -> index in lights, or -1
  std::vector<BsdfParams> bsdfParams; // materials[i]'s BSDF parameters: the flat array kernels read

  size_t triangleCount() const { return triMaterial.size(); }
  Vec3f vertex(size_t tri, int k) const { return positions[indices[3 * tri + k]]; }
  float triangleArea(size_t tri) const;
  Vec3f geometricNormal(size_t tri) const;  // normalize(cross(v1-v0, v2-v0)): the front side
  // Point at barycentrics (b1, b2): (1-b1-b2) v0 + b1 v1 + b2 v2.
  Vec3f pointAt(size_t tri, float b1, float b2) const {
    return vertex(tri, 0) * (1.f - b1 - b2) + vertex(tri, 1) * b1 + vertex(tri, 2) * b2;
  }
  const Material& material(size_t tri) const { return materials[triMaterial[tri]]; }
  // Texture coordinates at barycentrics (b1, b2).
  Vec2f uvAt(size_t tri, float b1, float b2) const {
    const Vec2f* uv = &cornerUVs[3 * tri];
    float b0 = 1.f - b1 - b2;
    return Vec2f{uv[0].x * b0 + uv[1].x * b1 + uv[2].x * b2, uv[0].y * b0 + uv[1].y * b1 + uv[2].y * b2};
  }
  // The vertex colour at barycentrics (b1, b2): white without vertex colours.
  RGB colorAt(size_t tri, float b1, float b2) const {
    if (cornerColors.empty()) return rgb(1.f);
    const RGB* c = &cornerColors[3 * tri];
    return c[0] * (1.f - b1 - b2) + c[1] * b1 + c[2] * b2;
  }
  // What a ray travelling along d sees of the suns with a disk once it leaves the scene (the
  // environment apart): for camera rays and rays that left a delta bounce, where no light
  // sample stood for the suns.
  RGB sunRadiance(Vec3f d) const {
    RGB L{};
    for (const DirectionalLight& dl : directionalLights) L += dl.radianceAlong(d);
    return L;
  }
  // Emitted radiance (front face) at barycentrics (b1, b2): Ke, times its texture.
  RGB emission(size_t tri, float b1, float b2) const {
    const Material& m = material(tri);
    if (m.keTexture < 0) return m.ke;
    Vec2f uv = uvAt(tri, b1, b2);
    return m.ke * textures[size_t(m.keTexture)].lookup(uv.x, uv.y);
  }
  // Opacity at barycentrics (b1, b2), in [0, 1].
  float opacity(size_t tri, float b1, float b2) const {
    const Material& m = material(tri);
    float a = m.opacity;
    if (m.opacityTexture >= 0) {
      Vec2f uv = uvAt(tri, b1, b2);
      a = clampf(a * average(textures[size_t(m.opacityTexture)].lookup(uv.x, uv.y)), 0.f, 1.f);
    }
    if (m.opacityCutoff >= 0.f) return a >= m.opacityCutoff ? 1.f : 0.f;
    return a;
  }
  bool hasMasks() const;
  // Radius of the bounding sphere, for the power of infinite lights.
  float sceneRadius() const { return 0.5f * bounds.diagonal(); }

  // Recomputes bounds, emitters and the light distribution. Call after any edit.
  void finalize();
  // Pmf of sampling the light for triangle tri (0 if not an emitter).
  float areaLightPmf(size_t tri) const { return triLightIndex[tri] >= 0 ? lightPmf[triLightIndex[tri]] : 0.f; }
  float environmentPmf() const;
  // The environment gives light: it is present and not black.
  bool environmentLit() const;
  // The environment's direct light is cosine VPLs across the portals (a constant sky with
  // portals; a map's is directional VPLs by its importance, vpl_generator.cpp).
  bool skyOnPortals() const { return environmentLit() && !portals.empty() && !environment.hasMap(); }
  float portalArea() const;
  // Sum over portals of area * cos(light direction, portal normal), lit side only: the
  // cross-section the portals offer to a directional light travelling along d.
  float portalCrossSection(Vec3f d) const;
};

}  // namespace plc
