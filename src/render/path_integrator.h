#pragma once
// Unidirectional path tracer: next-event estimation on every light type, MIS (power
// heuristic) between light and BSDF sampling for area and environment lights, Russian
// roulette. The unbiased reference the lightcuts integrators are measured against.
#include <cstdint>

#include "accel/tracer.h"
#include "core/rng.h"
#include "scene/scene.h"

namespace plc {

struct PathSettings {
  int maxDepth = -1;          // bounces; -1 = unlimited (Russian roulette ends paths)
  bool lightSampling = true;  // next-event estimation (false: BSDF sampling only, for tests)
  bool bsdfSampling = true;   // emission found by BSDF-sampled rays (false: NEE only, for tests)
  bool firstNonDelta = false; // the first vertex's delta lobes are left out (another estimator has them)
};

// Radiance arriving along the camera ray. rays counts the rays traced.
RGB pathRadiance(const Scene& scene, const Tracer& tracer, const PathSettings& settings, Ray ray, Pcg32& rng,
                 uint64_t& rays);

// Radiance leaving the first hit of `ray` (already found: `hit`) back along it, by the same
// path tracer; without its emission when `emission` is false.
RGB pathRadianceAtHit(const Scene& scene, const Tracer& tracer, const PathSettings& settings, const Ray& ray,
                      const Hit& hit, bool emission, Pcg32& rng, uint64_t& rays);

}  // namespace plc
