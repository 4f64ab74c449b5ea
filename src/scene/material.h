#pragma once
// Materials: the BSDF parameters (material/bsdf.h: Phong, conductor, plastic, dielectric,
// thin dielectric), emission, and textures: diffuse reflectance, emission, opacity (a mask)
// height (a bump map), normal maps and glTF's metallic-roughness maps. Emission is front-side only.
#include <vector>

#include "core/rgb.h"
#include "material/bsdf.h"

namespace plc {

struct Material : BsdfParams {
  RGB ke;               // emitted radiance, front face only
  int kdTexture = -1;   // index into Scene::textures; multiplies kd
  // Multiplies ks (Phong, conductors, plastic: Mitsuba's specularReflectance). A glossy VPL's
  // lobe does not depend on ks (its power does, from the point's BSDF): no per-point
  // parameters are kept for it.
  int ksTexture = -1;
  int keTexture = -1;   // multiplies ke
  // Opacity: the probability that a ray stops at the surface (every ray, shadow rays
  // included; Mitsuba's mask), the constant times the texture's channel average.
  float opacity = 1.f;
  int opacityTexture = -1;
  // A bump map: the height texture's luminance times bumpScale displaces the surface along
  // its normal for shading (Mitsuba's bumpmap), in units of the (u, v) parametrization.
  int bumpTexture = -1;
  float bumpScale = 1.f;
  // A normal map (glTF's normalTexture, Mitsuba 3's normalmap): linear texels t give the
  // tangent-space normal 2t - 1, x and y times normalScale, in the frame of dp/du, dp/dv and
  // the interpolated normal.
  int normalTexture = -1;
  float normalScale = 1.f;
  // glTF's metallic-roughness textures, resolved per point (render/surface.h). Set only when a
  // texture needs them; otherwise the loader maps the factors onto the material once.
  // metallic x the texture's blue channel is the probability that the point is a conductor
  // whose normal-incidence reflectance is the base colour (kd x kdTexture), drawn per point as
  // a mixture's component is (SurfacePoint::choice); otherwise it is the material as given
  // (plastic or Lambertian over the base colour). roughness x the green channel, squared, is
  // alpha.
  bool metallicRoughness = false;
  float metallic = 0.f, roughness = 1.f;
  int metallicTexture = -1, roughnessTexture = -1;
  // glTF's alphaMode MASK: opacity below the cutoff is 0, else 1 (negative: no cutoff).
  float opacityCutoff = -1.f;
  // A mixture of two materials (Mitsuba's blendbsdf and mixturebsdf): (1 - w) A + w B, w the
  // weight times its texture's channel average at the point. Each surface point draws one of
  // the two, B with probability w (render/surface.h, surfacePoint): an unbiased estimate of the
  // mixture, in every integrator alike. Its own BSDF fields are unused; its emission and
  // opacity are the shape's, and its components' are not read.
  int mixA = -1, mixB = -1;  // indices into Scene::materials
  float mixWeight = 0.f;
  int mixWeightTexture = -1;
  // Mixtures nest: the most draws a point makes here (0: not a mixture). The loaders refuse
  // more than kMaxMixDepth, which surfacePoint's draws then always reach the bottom of.
  int mixDepth = 0;
  bool mixed() const { return mixA >= 0; }
  // Makes this a mixture of materials a and b (their indices ia, ib); false if that would nest
  // deeper than kMaxMixDepth.
  bool mixOf(int ia, const Material& a, int ib, const Material& b, float weight) {
    mixA = ia;
    mixB = ib;
    mixWeight = weight;
    mixDepth = 1 + (a.mixDepth > b.mixDepth ? a.mixDepth : b.mixDepth);
    return mixDepth <= kMaxMixDepth;
  }
  static constexpr int kMaxMixDepth = 64;
  bool masked() const {
    if (opacityTexture >= 0) return true;
    return opacityCutoff >= 0.f ? opacity < opacityCutoff : opacity < 1.f;
  }
};

// f on every component that a point of material m can end up as (a mixture's leaves; nothing
// for a material that is not a mixture), `pool` the materials that m's indices refer to.
template <typename F>
void forEachComponent(std::vector<Material>& pool, const Material& m, const F& f) {
  if (!m.mixed()) return;
  std::vector<int> todo{m.mixA, m.mixB};
  while (!todo.empty()) {
    Material& c = pool[size_t(todo.back())];
    todo.pop_back();
    if (c.mixed()) {
      todo.push_back(c.mixA);
      todo.push_back(c.mixB);
    } else {
      f(c);
    }
  }
}

// glTF's roughness as plc's alpha: squared, at least 1e-4 unless 0 (smooth: a mirror, a clear
// coat).
inline float alphaFromRoughness(float rough) { return rough > 0.f ? (rough * rough > 1e-4f ? rough * rough : 1e-4f) : 0.f; }

}  // namespace plc
