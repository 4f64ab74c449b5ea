#pragma once
// Direct light at a shading point, for the VPL integrators' sampled direct light (`--direct
// sample`): every directional light exactly (one shadow ray each), and the area lights and
// the environment by next-event estimation, each sample one light sample (by power) and one
// BSDF sample combined by the power heuristic (Veach 1997). With
// portals the environment is sampled through them: a portal chosen by its solid angle, a
// direction uniform in it (spherical rectangles, Urena et al. 2013; by area for a
// parallelogram that is not a rectangle). Point lights are not handled here: they stay exact
// VPLs in the lightcut (a scene may have thousands), never clamped.
#include <cstdint>
#include <vector>

#include "accel/tracer.h"
#include "core/rng.h"
#include "lightcuts/vpl_shading.h"
#include "scene/scene.h"

namespace plc {

class DirectLighting {
 public:
  explicit DirectLighting(const Scene& scene);
  // No directional light, area light or environment: estimate() is always black.
  bool empty() const { return m_lights.empty() && m_scene.directionalLights.empty(); }
  // Reflected radiance toward sp.wo from those lights: the directional lights exactly, the
  // others with `samples` light and BSDF samples; `rays` counts the rays traced.
  // `strata`, if given, holds the first sample's two 2D numbers (light point, BSDF direction),
  // stratified across a pixel's camera samples; the rest come from rng.
  RGB estimate(const Tracer& tracer, const ShadingPoint& sp, Pcg32& rng, int samples, uint64_t& rays,
               const Vec2f* strata = nullptr) const;

 private:
  const Scene& m_scene;
  std::vector<int> m_lights;  // indices into scene.lights: area and environment lights
  std::vector<float> m_cdf;   // m_lights.size() + 1 entries
  std::vector<float> m_pmf;   // by scene light index (0 for point and directional lights)
  float m_environmentPmf = 0.f;
};

}  // namespace plc
