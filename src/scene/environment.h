#pragma once
// The environment: light from infinitely far away, seen by rays that leave the scene. Either
// a constant radiance or a lat-long image (an environment map) times a scale, in the map's
// own frame turned into the scene by a rotation. Maps follow Mitsuba's envmap convention:
// local +y is up, the image's top row looks up, and u = atan2(x, -z) / (2 pi) across.
// Texels are looked up nearest (as pbrt-v4's image infinite light does), so the sampling
// density below is exactly proportional to the map's mean channel, times sin(theta) per row.
#include <vector>

#include "core/frame.h"
#include "core/rgb.h"
#include "core/sampling.h"

namespace plc {

// A piecewise-constant density on [0,1)^2 of nu x nv cells (pbrt's Distribution2D): rows
// by their marginal, then the cell in the row.
struct Distribution2D {
  int nu = 0, nv = 0;
  std::vector<float> func, cdf;                // nv rows of nu cells; of nu + 1 entries
  std::vector<float> rowIntegral;              // each row's mean
  std::vector<float> marginalCdf;              // nv + 1
  float integral = 0.f;                        // the mean over all cells
  // f: nv rows of nu non-negative values.
  void build(const std::vector<float>& f, int nu, int nv);
  // A point and its density on [0,1)^2 (0: the function is zero everywhere).
  Vec2f sample(float u1, float u2, float& pdf) const;
  float pdf(Vec2f p) const;
};

struct EnvironmentLight {
  RGB radiance;  // a constant sky's radiance, or the map's scale
  // The map: width x height linear RGB texels, row 0 at the top; empty for a constant sky.
  int width = 0, height = 0;
  std::vector<RGB> texels;
  // The world directions of the map's local x, y and z axes (orthonormal: a rotation, or
  // one with a mirror).
  Vec3f axes[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  Distribution2D distribution;  // by the texels' mean channel times sin(theta); built by finalize()

  bool hasMap() const { return width > 0; }
  // Fills `distribution` (call after editing the texels).
  void finalize();
  // Radiance arriving from direction w (unit, pointing away from the scene toward the sky).
  RGB eval(Vec3f w) const;
  // A direction toward the sky by the map's importance, with its solid-angle pdf (false:
  // none, the map is black). Only for a map.
  bool sample(float u1, float u2, Vec3f& w, float& pdf) const;
  float pdf(Vec3f w) const;
  // A light sample for a shading point of normal n: a map by its importance, a constant sky
  // cosine-weighted about n (the part of it a diffuse surface sees); false: none. And the
  // pdf of w under that sampling.
  bool sampleFor(Vec3f n, float u1, float u2, Vec3f& w, float& pdf) const {
    if (hasMap()) return sample(u1, u2, w, pdf);
    Vec3f local = sampleCosineHemisphere(u1, u2);
    w = Frame::fromNormal(n).toWorld(local);
    pdf = cosineHemispherePdf(local.z);
    return pdf > 0.f;
  }
  float pdfFor(Vec3f n, Vec3f w) const { return hasMap() ? pdf(w) : cosineHemispherePdf(dot(n, w)); }
  // The light's luminance per unit area that crosses a plane of normal n toward the side n
  // points to (a portal's, n into the interior): the integral of luminance(L(w))
  // max(0, -w.n) over directions w toward the sky; and the integral of luminance(L) over the
  // whole sphere. Both for the light's power, which picks the lights that paths start from.
  double luminanceThrough(Vec3f n) const;
  double luminanceIntegral() const;

  Vec3f toLocal(Vec3f w) const { return Vec3f{dot(w, axes[0]), dot(w, axes[1]), dot(w, axes[2])}; }
  Vec3f toWorld(Vec3f v) const { return axes[0] * v.x + axes[1] * v.y + axes[2] * v.z; }
  // (u, v) of a local direction and back: phi = 2 pi u, theta = pi v from local +y.
  static Vec2f directionToUv(Vec3f d);
  static Vec3f uvToDirection(Vec2f uv);
  RGB texel(Vec2f uv) const;
  // The solid angle of a texel of row y: (2 pi / width) (cos theta0 - cos theta1).
  double texelSolidAngle(int y) const;
};

}  // namespace plc
