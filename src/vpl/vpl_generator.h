#pragma once
// VPL generation by light tracing (instant radiosity, Keller 1997): light paths start on
// lights chosen by power and leave indirect VPLs at every hit, with Russian roulette.
// Indirect VPLs re-emit with the surface's whole BSDF, one VPL per lobe: an oriented VPL for
// the diffuse lobe, a glossy VPL for the glossy one. Light paths carry Veach's adjoint
// correction for shading normals (material/bsdf.h).
// Direct lights: each point and directional light is one exact VPL; each path from an area
// light leaves a cosine VPL at its start; the environment is a fixed set of stratified
// directional VPLs.
// Portals (Scene::portals): paths from directional and environment lights start on them
// (the outside checked with one occlusion ray), and the environment's direct light is a
// fixed set of stratified cosine VPLs across them with the sky's radiance, so that every
// VPL lands inside.
#include <cstdint>

#include "accel/tracer.h"
#include "scene/scene.h"
#include "vpl/vpl_set.h"

namespace plc {

struct VplSettings {
  size_t count = 100000;  // target total, direct lights included
  uint64_t seed = 0;
  uint64_t iteration = 0;  // each iteration draws an independent set
  // VPLs for the environment's direct light (directions, or points on the portals);
  // 0: count/16, between 64 and 4096.
  size_t environmentDirections = 0;
  // false: no VPLs for the direct light of area, directional and environment lights (the
  // renderer samples it, render/direct_light.h); the paths still start there. Point lights
  // stay exact VPLs.
  bool directVpls = true;
};

VplSet generateVpls(const Scene& scene, const Tracer& tracer, const VplSettings& settings);

}  // namespace plc
