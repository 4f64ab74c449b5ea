#pragma once
// Materials: the BSDF parameters (material/bsdf.h: Phong, conductor, plastic, dielectric,
// thin dielectric), emission, and textures: diffuse reflectance, emission, opacity (a mask)
// and height (a bump map). Emission is front-side only.
#include "core/rgb.h"
#include "material/bsdf.h"

namespace plc {

struct Material : BsdfParams {
  RGB ke;               // emitted radiance, front face only
  int kdTexture = -1;   // index into Scene::textures; multiplies kd
  int keTexture = -1;   // multiplies ke
  // Opacity: the probability that a ray stops at the surface (every ray, shadow rays
  // included; Mitsuba's mask), the constant times the texture's channel average.
  float opacity = 1.f;
  int opacityTexture = -1;
  // A bump map: the height texture's luminance times bumpScale displaces the surface along
  // its normal for shading (Mitsuba's bumpmap), in units of the (u, v) parametrization.
  int bumpTexture = -1;
  float bumpScale = 1.f;
  bool masked() const { return opacity < 1.f || opacityTexture >= 0; }
};

}  // namespace plc
