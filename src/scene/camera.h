#pragma once
// Pinhole perspective camera. Raster (0,0) is the top-left corner; +x right, +y down.
#include "accel/ray.h"
#include "core/math.h"
#include "core/rng.h"

namespace plc {

struct Camera {
  Vec3f eye, forward, right, up;  // orthonormal basis
  float tanHalfFov = 1.f;         // tan(fov_y / 2)
  int width = 0, height = 0;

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
  // The camera ray through a uniformly jittered point of pixel (x, y): the box pixel filter.
  PLC_HOST_DEVICE Ray jitteredRay(int x, int y, Pcg32& rng) const {
    float u = rng.next(), v = rng.next();
    return pixelRay(x, y, Vec2f{u, v});
  }
};

}  // namespace plc
