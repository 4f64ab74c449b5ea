#pragma once
// Perspective camera: a pinhole, or a thin lens (Mitsuba's thinlens: rays from a point of the
// aperture disk through the point of the pixel's ray on the plane in focus). Raster (0,0) is
// the top-left corner; +x right, +y down. The pixel filter is a box (the pixel's area, the
// default), or a separable tent or Gaussian (Mitsuba's and pbrt's), sampled by its inverse
// distribution: each camera sample has weight 1, so a pixel's mean is the filter's weighted
// mean of the radiance around it, what a renderer that splats filter weights converges to.
#include <algorithm>
#include <cmath>
#include <vector>

#include "accel/ray.h"
#include "core/math.h"
#include "core/rng.h"
#include "core/sampling.h"

namespace plc {

// The largest image width or height (scene files, the command line, checkpoints).
constexpr int kMaxResolution = 16384;

enum class PixelFilter : uint8_t { Box, Tent, Gaussian };

struct Camera {
  static constexpr int kFilterTable = 256;
  Vec3f eye, forward, right, up;  // orthonormal basis
  float tanHalfFov = 1.f;         // tan(fov_y / 2)
  int width = 0, height = 0;
  float lensRadius = 0.f;     // thin lens: the aperture's radius (0: a pinhole)
  float focusDistance = 1.f;  // thin lens: the distance of the plane in focus, along forward
  PixelFilter filter = PixelFilter::Box;
  float filterParam = 0.f;  // the Gaussian's standard deviation (pixels)
  float filterRadius = 0.5f;  // where the filter ends (pixels from the centre)
  // Not a box: the offset from the pixel's centre, per axis, at u = k / kFilterTable of the
  // filter's distribution (its inverse CDF; linear in between).
  float filterInverse[kFilterTable + 1] = {};
  // Not a box: samples stay on the film, so that a pixel within the filter's radius of the
  // image's edge takes its filter cut off there (Mitsuba's default); else they may leave it
  // (pbrt's, whose film samples beyond its edge).
  bool filterInFilm = false;

  static Camera lookAt(Vec3f eye, Vec3f target, Vec3f upHint, float fovYDegrees, int width, int height) {
    Camera c;
    c.eye = eye;
    c.forward = normalize(target - eye);
    c.right = normalize(cross(c.forward, upHint));
    c.up = cross(c.right, c.forward);
    c.tanHalfFov = tanf(fovYDegrees * (kPi / 360.f));
    c.width = width;
    c.height = height;
    return c;
  }

  // Direction through raster position (px, py) in pixels (continuous).
  PLC_HOST_DEVICE Vec3f direction(float px, float py) const {
    float aspect = float(width) / float(height);
    float sx = (2.f * px / float(width) - 1.f) * aspect * tanHalfFov;
    float sy = (1.f - 2.f * py / float(height)) * tanHalfFov;
    return normalize(forward + right * sx + up * sy);
  }

  // The filter's offset from a pixel's centre along one axis for u in [0, 1).
  PLC_HOST_DEVICE float filterOffset(float u) const {
    float t = u * float(kFilterTable);
    int k = t < 0.f ? 0 : t >= float(kFilterTable - 1) ? kFilterTable - 1 : int(t);
    return filterInverse[k] + (filterInverse[k + 1] - filterInverse[k]) * (t - float(k));
  }

  // The share of the filter's samples below an offset t: filterOffset's inverse.
  PLC_HOST_DEVICE float filterCdf(float t) const {
    if (!(t > filterInverse[0])) return 0.f;
    if (!(t < filterInverse[kFilterTable])) return 1.f;
    int lo = 0, hi = kFilterTable;
    while (hi - lo > 1) {
      int mid = (lo + hi) / 2;
      if (filterInverse[mid] <= t) lo = mid;
      else hi = mid;
    }
    float a = filterInverse[lo], b = filterInverse[lo + 1];
    return (float(lo) + (b > a ? (t - a) / (b - a) : 0.f)) / float(kFilterTable);
  }
  // The offset for u of a pixel whose centre is at c on an axis of n pixels: where samples
  // stay on the film and the filter reaches past its edge, drawn from the part on the film.
  PLC_HOST_DEVICE float filterOffsetOnAxis(float u, float c, int n) const {
    const float lo = -c, hi = float(n) - c;
    if (!filterInFilm || (lo <= -filterRadius && hi >= filterRadius)) return filterOffset(u);
    const float a = filterCdf(lo), b = filterCdf(hi);
    return minf(hi, maxf(lo, filterOffset(a + u * (b - a))));
  }

  // The camera ray of the point u in [0,1)^2 of pixel (x, y): the point itself with the box
  // filter, else the filter's sample for u around the pixel's centre.
  PLC_HOST_DEVICE Ray pixelRay(int x, int y, Vec2f u) const {
    if (filter == PixelFilter::Box) return Ray{eye, direction(float(x) + u.x, float(y) + u.y), kInfinity};
    const float cx = float(x) + 0.5f, cy = float(y) + 0.5f;
    return Ray{eye, direction(cx + filterOffsetOnAxis(u.x, cx, width), cy + filterOffsetOnAxis(u.y, cy, height)), kInfinity};
  }
  // The same from the point `lens` in [0,1)^2 of a thin lens's aperture (a pinhole ignores it).
  PLC_HOST_DEVICE Ray pixelRay(int x, int y, Vec2f u, Vec2f lens) const {
    Ray r = pixelRay(x, y, u);
    if (!(lensRadius > 0.f)) return r;
    Vec3f focus = eye + r.d * (focusDistance / dot(r.d, forward));
    Vec2f l = sampleConcentricDisk(lens.x, lens.y);
    Vec3f o = eye + (right * l.x + up * l.y) * lensRadius;
    return Ray{o, normalize(focus - o), kInfinity};
  }
  // pixelRay at `u` from an aperture point drawn from rng where there is a lens.
  PLC_HOST_DEVICE Ray pixelRay(int x, int y, Vec2f u, Pcg32& rng) const {
    if (!(lensRadius > 0.f)) return pixelRay(x, y, u);
    float a = rng.next(), b = rng.next();
    return pixelRay(x, y, u, Vec2f{a, b});
  }
  // The camera ray of a uniformly drawn u for pixel (x, y) (and, with a thin lens, two more
  // numbers for the aperture).
  PLC_HOST_DEVICE Ray jitteredRay(int x, int y, Pcg32& rng) const {
    float u = rng.next(), v = rng.next();
    return pixelRay(x, y, Vec2f{u, v}, rng);
  }
};

// The filter's weight at an offset x (pixels) along one axis, for the filter's param and
// radius r: the tent 1 - |x| / r, the Gaussian exp(-x^2 / 2 param^2) less its value at r
// (Mitsuba's and pbrt's windowed Gaussian), both 0 beyond r.
inline float pixelFilterWeight(PixelFilter f, float param, float r, float x) {
  x = fabsf(x);
  if (x >= r) return 0.f;
  if (f == PixelFilter::Tent) return maxf(0.f, 1.f - x / r);
  if (f == PixelFilter::Gaussian) {
    float a = -1.f / (2.f * param * param);
    return maxf(0.f, expf(a * x * x) - expf(a * r * r));
  }
  return 1.f;
}

// Sets the camera's pixel filter and tabulates its inverse distribution: param is the
// Gaussian's standard deviation, radius where the tent or the Gaussian ends (pixels; the box
// ignores both and covers its pixel).
inline void setPixelFilter(Camera& c, PixelFilter f, float param, float radius) {
  c.filter = f;
  c.filterParam = f == PixelFilter::Gaussian ? param : 0.f;
  c.filterRadius = f == PixelFilter::Box ? 0.5f : radius;
  if (f == PixelFilter::Box) {
    for (int k = 0; k <= Camera::kFilterTable; ++k) c.filterInverse[k] = float(k) / Camera::kFilterTable - 0.5f;
    return;
  }
  // The CDF on a fine grid (trapezoids), then inverted at kFilterTable + 1 levels.
  constexpr int n = 8192;
  const double r = c.filterRadius, dx = 2.0 * r / n;
  std::vector<double> cdf(n + 1, 0.0);
  for (int i = 0; i < n; ++i)
    cdf[i + 1] = cdf[i] + 0.5 * dx * (double(pixelFilterWeight(f, param, float(r), float(-r + dx * i))) +
                                      double(pixelFilterWeight(f, param, float(r), float(-r + dx * (i + 1)))));
  int i = 0;
  for (int k = 0; k <= Camera::kFilterTable; ++k) {
    double target = cdf[n] * double(k) / Camera::kFilterTable;
    while (i < n - 1 && cdf[i + 1] < target) ++i;
    double seg = cdf[i + 1] - cdf[i], t = seg > 0.0 ? (target - cdf[i]) / seg : 0.0;
    c.filterInverse[k] = float(-r + dx * (double(i) + std::min(1.0, std::max(0.0, t))));
  }
  c.filterInverse[0] = float(-r);
  c.filterInverse[Camera::kFilterTable] = float(r);
}

}  // namespace plc
