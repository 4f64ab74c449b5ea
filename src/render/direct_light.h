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

// The BSDF sample that estimate() drew for its last light sample, and what its ray found, for
// a caller that continues a path (or estimates something else) along the same direction
// instead of drawing and tracing one more. `sampled` false: estimate() drew none (no area
// light or environment), the caller samples on its own.
struct TracedBsdfSample {
  bool sampled = false;
  bool valid = false;  // a direction on the shading normal's side of the surface, traced
  BsdfSample bs;
  Ray ray;
  bool found = false;  // ray hit something: hit
  Hit hit;
  bool coat = false;  // sampled: a very glossy plastic's (Bsdf::splitsCoat) coat lobe was chosen, not its base
  // Back to the values above, field by field: `*this = TracedBsdfSample{}` built a zeroed
  // temporary and copied it in, which stalled on store forwarding (5% of estimate()'s samples).
  void reset() {
    sampled = false;
    valid = false;
    bs = BsdfSample{};
    ray = Ray{};
    found = false;
    hit = Hit{};
    coat = false;
  }
};

class DirectLighting {
 public:
  explicit DirectLighting(const Scene& scene);
  // Whether the environment, the only light that estimate() samples, through portals, is
  // left to BSDF samples alone at p: where the portals' solid angle is at least
  // kSkyByBsdfSolidAngle (a lower bound above a rectangle, the estimate from the centre
  // beside it), a cosine-weighted BSDF sample leaves through them with probability about
  // 3% or more. The path-traced compensation's vertices use it, where the light sample's
  // setup (a spherical rectangle per portal) and shadow ray cost more than they save:
  // measured on the blinds, 14% of an iteration's time at the same variance, and the same
  // cost with the sun taken out (docs/results.md). The shading points the camera sees always
  // sample the sky.
  static constexpr float kSkyByBsdfSolidAngle = 0.1f;
  bool skyByBsdf(Vec3f p) const;
  // No directional light, area light or environment: estimate() is always black.
  bool empty() const { return m_lights.empty() && m_scene.directionalLights.empty(); }
  // Reflected radiance toward sp.wo from those lights: the directional lights exactly, the
  // others with `samples` light and BSDF samples; `rays` counts the rays traced.
  // `strata`, if given, holds the first sample's two 2D numbers (light point, BSDF direction),
  // stratified across a pixel's camera samples; the rest come from rng. `traced`, if given,
  // receives the last sample's BSDF direction and its ray's closest hit (unbounded), delta
  // lobes included (which estimate() itself leaves out).
  RGB estimate(const Tracer& tracer, const ShadingPoint& sp, Pcg32& rng, int samples, uint64_t& rays,
               const Vec2f* strata = nullptr, TracedBsdfSample* traced = nullptr) const;

 private:
  const Scene& m_scene;
  std::vector<int> m_lights;  // indices into scene.lights: area and environment lights
  std::vector<float> m_cdf;   // m_lights.size() + 1 entries
  std::vector<float> m_pmf;   // by scene light index (0 for point and directional lights)
  float m_environmentPmf = 0.f;
  bool m_skyOnlyPortals = false;  // the environment is the only sampled light, through portals
  std::vector<char> m_portalRect;  // per portal: a rectangle (sampled by solid angle)
};

}  // namespace plc
