// Whether Embree's ray packets would speed up a lightcut's shadow rays: groups of 8 shadow
// rays from one surface point that the camera sees to 8 others (as a cut's representatives
// are), traced one by one (rtcOccluded1, what plc does), as one rtcOccluded8 packet, and as a
// stream (rtcOccluded1M, coherent). Prints Mrays/s for each, interleaved, on all cores.
//
// Usage: plc_packets [SCENE] (default: the blinds)
#include <embree3/rtcore.h>
#include <tbb/parallel_for.h>

#include <algorithm>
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
  // The same Embree scene as Tracer's (embree_tracer.cpp), for the packet calls.
  RTCDevice device = rtcNewDevice(nullptr);
  RTCScene rs = rtcNewScene(device);
  rtcSetSceneFlags(rs, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(rs, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                        3 * sizeof(float), scene.positions.size()));
  for (size_t i = 0; i < scene.positions.size(); ++i) {
    v[3 * i] = scene.positions[i].x;
    v[3 * i + 1] = scene.positions[i].y;
    v[3 * i + 2] = scene.positions[i].z;
  }
  auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                             3 * sizeof(uint32_t), scene.triangleCount()));
  std::copy(scene.indices.begin(), scene.indices.end(), idx);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(rs, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(rs);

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
  const int groups = 1 << 16;
  std::vector<Ray> rays;
  for (int g = 0; g < groups; ++g) {
    size_t a = size_t(rng.next() * float(points.size())) % points.size();
    for (int k = 0; k < 8;) {
      size_t b = size_t(rng.next() * float(points.size())) % points.size();
      if (lengthSquared(points[b] - points[a]) < 1e-4f) continue;
      rays.push_back(spawnShadowRay(points[a], normals[a], points[b], normals[b]));
      ++k;
    }
  }
  auto toEmbree = [](const Ray& r, RTCRay& e) {
    e = RTCRay{r.o.x, r.o.y, r.o.z, 0.f, r.d.x, r.d.y, r.d.z, 0.f, r.tmax, ~0u, 0u, 0u};
  };
  const char* names[3] = {"single (rtcOccluded1)", "packet (rtcOccluded8)", "stream (rtcOccluded1M)"};
  for (int rep = 0; rep < 9; ++rep) {
    const int mode = rep % 3;
    std::atomic<long> blocked{0};
    auto t0 = std::chrono::steady_clock::now();
    tbb::parallel_for(tbb::blocked_range<int>(0, groups, 256), [&](const tbb::blocked_range<int>& range) {
      long local = 0;
      for (int g = range.begin(); g < range.end(); ++g) {
        const Ray* r = &rays[size_t(g) * 8];
        if (mode == 0) {
          for (int k = 0; k < 8; ++k) local += tracer.occluded(r[k]);
          continue;
        }
        RTCIntersectContext ctx;
        rtcInitIntersectContext(&ctx);
        if (mode == 1) {
          alignas(32) RTCRay8 p;
          alignas(32) int valid[8];
          for (int k = 0; k < 8; ++k) {
            valid[k] = -1;
            p.org_x[k] = r[k].o.x, p.org_y[k] = r[k].o.y, p.org_z[k] = r[k].o.z;
            p.dir_x[k] = r[k].d.x, p.dir_y[k] = r[k].d.y, p.dir_z[k] = r[k].d.z;
            p.tnear[k] = 0.f, p.tfar[k] = r[k].tmax, p.time[k] = 0.f;
            p.mask[k] = ~0u, p.id[k] = unsigned(k), p.flags[k] = 0u;
          }
          rtcOccluded8(valid, rs, &ctx, &p);
          for (int k = 0; k < 8; ++k) local += p.tfar[k] < 0.f;
        } else {
          ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
          RTCRay e[8];
          for (int k = 0; k < 8; ++k) toEmbree(r[k], e[k]);
          rtcOccluded1M(rs, &ctx, e, 8, sizeof(RTCRay));
          for (int k = 0; k < 8; ++k) local += e[k].tfar < 0.f;
        }
      }
      blocked += local;
    });
    double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-24s %6.2f Mrays/s  (blocked %.3f)\n", names[mode], double(rays.size()) / s / 1e6,
                double(blocked) / double(rays.size()));
  }
  rtcReleaseScene(rs);
  rtcReleaseDevice(device);
  return 0;
}
