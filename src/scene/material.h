#pragma once
// Materials: the BSDF parameters (material/bsdf.h: Phong, conductor, plastic, dielectric,
// thin dielectric), emission, and a diffuse texture. Emission is front-side only.
#include "core/rgb.h"
#include "material/bsdf.h"

namespace plc {

struct Material : BsdfParams {
  RGB ke;               // emitted radiance, front face only
  int kdTexture = -1;   // index into Scene::textures; multiplies kd
};

}  // namespace plc
