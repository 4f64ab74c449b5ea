#pragma once
// One iteration's VPLs, by kind (host side).
#include <cstddef>
#include <vector>

#include "material/bsdf.h"
#include "vpl/vpl.h"

namespace plc {

// Everything one iteration's VPLs take: built, used and freed whole.
struct VplSet {
  std::vector<Vpl> lights[3];   // omni, oriented, directional (indexed by LightKind)
  std::vector<GlossyVpl> glossy;
  size_t indirect = 0;  // how many of the oriented and glossy VPLs are indirect
  size_t lightPaths = 0;
  const BsdfParams* params = nullptr;  // the scene's materials
  // Where some surfaces' parameters vary per point (glTF textures): the scene's materials
  // followed by those points' (vpl_generator.cpp); empty otherwise.
  std::vector<BsdfParams> ownParams;
  // The materials that non-Phong glossy VPLs name (their lobeMaterial).
  const BsdfParams* materials() const { return ownParams.empty() ? params : ownParams.data(); }

  std::vector<Vpl>& of(LightKind k) { return lights[int(k)]; }
  const std::vector<Vpl>& of(LightKind k) const { return lights[int(k)]; }
  size_t count(LightKind k) const { return k == LightKind::Glossy ? glossy.size() : lights[int(k)].size(); }
  size_t size() const { return lights[0].size() + lights[1].size() + lights[2].size() + glossy.size(); }
  size_t bytes() const {
    return (lights[0].size() + lights[1].size() + lights[2].size()) * sizeof(Vpl) + glossy.size() * sizeof(GlossyVpl) +
           ownParams.size() * sizeof(BsdfParams);
  }
};

}  // namespace plc
