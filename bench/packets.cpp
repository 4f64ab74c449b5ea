// Whether packets speed up a lightcut's shadow rays: groups of 8 shadow rays from one surface
// point that the camera sees to 8 others (as a cut's representatives are), traced one by one
// (Tracer::occluded(ray)) and as one packet (Tracer::occluded(rays, 8, blocked):
// rtcOccluded8). Prints Mrays/s for each, interleaved, on all cores.
//
// Usage: plc_packets [SCENE] (default: the blinds)
#include <tbb/parallel_for.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <vector>

#include "accel/tracer.h"
#include "core/rng.h"
#include "scene/scene_loader.h"

using namespace plc;

int main(int argc, char** argv) {
  std::string path = argc > 1 ? argv[1] : std::string(PLC_SOURCE_DIR) + "/scenes/blinds/blinds.json";
  Scene scene = loadScene(path).scene;
  Tracer tracer(scene);

  // Surface points the camera sees, and groups of 8 segments from one of them to 8 others.
  Pcg32 rng = makeRng(1, 2);
  const Camera& cam = scene.camera;
  std::vector<Vec3f> points, normals;
  while (points.size() < (1u << 18)) {
    Ray ray{cam.eye, cam.direction(rng.next() * cam.width, rng.next() * cam.height), kInfinity};
    Hit hit;
    if (!tracer.intersect(ray, hit)) continue;
    Vec3f ng = scene.geometricNormal(hit.prim);
    points.push_back(ray.o + ray.d * hit.t);
    normals.push_back(dot(ng, ray.d) < 0 ? ng : -ng);
  }
  constexpr int kGroup = Tracer::kPacketSize;
  const int groups = 1 << 16;
  std::vector<Ray> rays;
  for (int g = 0; g < groups; ++g) {
    size_t a = size_t(rng.next() * float(points.size())) % points.size();
    for (int k = 0; k < kGroup;) {
      size_t b = size_t(rng.next() * float(points.size())) % points.size();
      if (lengthSquared(points[b] - points[a]) < 1e-4f) continue;
      rays.push_back(spawnShadowRay(points[a], normals[a], points[b], normals[b]));
      ++k;
    }
  }
  const char* names[2] = {"single (rtcOccluded1)", "packet (rtcOccluded8)"};
  for (int rep = 0; rep < 6; ++rep) {
    const int mode = rep % 2;
    std::atomic<long> blocked{0};
    auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<int>(0, groups, 256), [&](const tbb::blocked_range<int>& range) {
      long local = 0;
      for (int g = range.begin(); g < range.end(); ++g) {
        const Ray* r = &rays[size_t(g) * kGroup];
        if (mode == 0) {
          for (int k = 0; k < kGroup; ++k) local += tracer.occluded(r[k]);
        } else {
          bool b[kGroup];
          tracer.occluded(r, kGroup, b);
          for (int k = 0; k < kGroup; ++k) local += b[k];
        }
      }
      blocked += local;
    });
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-22s %6.2f Mrays/s  (blocked %.3f)\n", names[mode], double(rays.size()) / s / 1e6,
                double(blocked) / double(rays.size()));
  }
  return 0;
}
