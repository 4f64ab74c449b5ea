#pragma once
// Virtual point lights: the point lights Lightcuts clusters. Three kinds, each in its own
// tree because their bounds differ (Walter 2005 sec. 4):
//   omni        point lights, intensity I (W/sr) in every direction
//   oriented    cosine emitters: I(w) = I0 max(0, cos(n, w)); points sampled on area lights
//               and the indirect VPLs left along light paths
//   directional a direction of travel d and irradiance E: the directional light, and
//               directions sampled from the environment
#include <cstdint>

#include "core/rgb.h"

namespace plc {

enum class LightKind : int { Omni = 0, Oriented = 1, Directional = 2 };
constexpr int kLightKinds = 3;

// One VPL: a flat POD (36 bytes) that CPU and GPU kernels read as it is.
struct Vpl {
  Vec3f p;    // position (unused for directional)
  Vec3f n;    // oriented: the emitting normal; directional: the direction light travels
  RGB power;  // omni: intensity; oriented: I0 along n; directional: irradiance
};

}  // namespace plc
