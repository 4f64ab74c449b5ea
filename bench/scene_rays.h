#pragma once
// The rays of the occlusion and closest-hit micro-benchmarks: `cameraRays` camera rays through
// random points of the image and, from each hit, one cosine-weighted bounce ray.
#include <vector>

#include "accel/tracer.h"
#include "core/frame.h"
#include "core/rng.h"
#include "core/sampling.h"
#include "scene/scene.h"

namespace plc {

inline std::vector<Ray> cameraAndBounceRays(const Scene& scene, const Tracer& tracer, int cameraRays) {
  std::vector<Ray> rays;
  Pcg32 rng = makeRng(1, 2);
  const Camera& cam = scene.camera;
  for (int i = 0; i < cameraRays; ++i) {
    Ray ray{cam.eye, cam.direction(rng.next() * cam.width, rng.next() * cam.height), kInfinity};
    rays.push_back(ray);
    Hit hit;
    if (tracer.intersect(ray, hit)) {
      Vec3f ng = scene.geometricNormal(hit.prim);
      Vec3f n = dot(ng, ray.d) < 0 ? ng : -ng;
      Vec3f p = ray.o + ray.d * hit.t;
      rays.push_back(spawnRay(p, n, Frame::fromNormal(n).toWorld(sampleCosineHemisphere(rng.next(), rng.next()))));
    }
  }
  return rays;
}

}  // namespace plc
