#pragma once
// A physically based daylight: the sky of Preetham, Shirley and Smits 1999 ("A Practical
// Analytic Model for Daylight") baked into a lat-long environment map, and the sun as a
// directional light with a disk, its radiance the solar spectrum (a 5778 K black body)
// through the atmosphere of the same paper's appendix (Rayleigh and aerosol scattering,
// ozone absorption, Kasten's air mass). Turbidity T in [1, 10] sets the aerosols.
//
// Units are Mitsuba's for its sky and sun: radiance per nanometre (W m^-2 sr^-1 nm^-1),
// projected to linear sRGB so that a flat spectrum of 1 has luminance Y = 1. Mitsuba's sun
// keeps its power when its disk is scaled (sunRadiusScale), and so does this one. What
// differs from Mitsuba 0.6: its sky is Hosek and Wilkie 2012 (brighter and bluer near the
// horizon and around the sun at low elevation; with no ground albedo parameter here) and its
// sun uses the measured solar spectrum and absorption tables (the black body and the fitted
// ozone band here are within a few percent in the visible).
#include "core/rgb.h"
#include "scene/environment.h"

namespace plc {

struct DirectionalLight;

struct SkySettings {
  Vec3f up{0, 0, 1};     // the zenith in the scene
  Vec3f toSun{0, 0, 1};  // unit direction toward the sun (above the horizon)
  float turbidity = 3.f;
  float skyScale = 1.f;
  float sunScale = 1.f;
  float sunRadiusScale = 1.f;
  int resolution = 512;  // the sky map's width (height: half of it)
};

// The sky's radiance toward direction w (unit), 0 below the horizon.
RGB preethamSky(const SkySettings& s, Vec3f w);
// The sun disk's radiance (before sunScale) at the sun's zenith angle.
RGB sunRadiance(float zenith, float turbidity);
// The sun's angular radius before sunRadiusScale, radians (Mitsuba's 0.5358 degree diameter).
constexpr float kSunRadius = 0.5358f * 0.5f * 3.14159265f / 180.f;

// The sky as a map (env: texels, axes, radiance = skyScale) and the sun as a light.
void bakeSky(const SkySettings& s, EnvironmentLight& env);
DirectionalLight makeSun(const SkySettings& s);

}  // namespace plc
