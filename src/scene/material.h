#pragma once
// Materials: Lambertian Kd plus the normalized modified Phong lobe (Ks, Ns), whose BSDF is
// material/bsdf.h. Surfaces reflect on both sides; emission is front-side only.
#include "core/rgb.h"
#include "material/bsdf.h"

namespace plc {

struct Material {
  RGB kd;               // Lambertian albedo (multiplied by the texture when kdTexture >= 0)
  RGB ks;               // Phong lobe weight
  float ns = 1.f;       // Phong exponent
  RGB ke;               // emitted radiance, front face only
  int kdTexture = -1;   // index into Scene::textures
};

}  // namespace plc
