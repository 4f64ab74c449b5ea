#pragma once
// Perspective camera: a pinhole, or a thin lens (Mitsuba's thinlens: rays from a point of the
// aperture disk through the point of the pixel's ray on the plane in focus). Raster (0,0) is
// the top-left corner; +x right, +y down.
#include "accel/ray.h"
#include "core/math.h"
#include "core/rng.h"
#include "core/sampling.h"

namespace plc {

struct Camera {
  Vec3f eye, forward, right, up;  // orthonormal basis
  float tanHalfFov = 1.f;         // tan(fov_y / 2)
  int width = 0, height = 0;
  float lensRadius = 0.f;     // thin lens: the aperture's radius (0: a pinhole)
  float focusDistance = 1.f;  // thin lens: the distance of the plane in focus, along forward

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

  // The camera ray through the point (u, v) in [0,1)^2 of pixel (x, y).
  PLC_HOST_DEVICE Ray pixelRay(int x, int y, Vec2f u) const {
    return Ray{eye, direction(float(x) + u.x, float(y) + u.y), kInfinity};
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
  // The camera ray through a uniformly jittered point of pixel (x, y): the box pixel filter
  // (and, with a thin lens, two more numbers for the aperture).
  PLC_HOST_DEVICE Ray jitteredRay(int x, int y, Pcg32& rng) const {
    float u = rng.next(), v = rng.next();
    return pixelRay(x, y, Vec2f{u, v}, rng);
  }
};

}  // namespace plc
